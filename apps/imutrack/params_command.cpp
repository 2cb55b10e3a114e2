#include "params_command.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "imutrack/logs/csv_numbers.hpp"
#include "imutrack/tracker/tracker_param_table.hpp"
#include "tracking_options.hpp"

namespace imutrack {

namespace {

// What a parameter may be: a number's range, a choice's values, or its kind.
std::string allowed(const TrackerParam& p) {
  switch (p.kind) {
    case ParamKind::number: {
      const std::string min = format_shortest(p.min);
      if (std::isfinite(p.max)) return min + " to " + format_shortest(p.max);
      return (p.above_min ? "> " : ">= ") + min;
    }
    case ParamKind::choice:
      return p.choices;
    case ParamKind::boolean:
      return "on, off";
    case ParamKind::vector3:
      return "three numbers";
    case ParamKind::matrix3:
      return "a 3x3 matrix";
    case ParamKind::quaternion:
      return "a unit quaternion";
  }
  return "";
}

// Characters on a terminal, not bytes: "m/s²" is 4 wide.
std::size_t display_width(const std::string& text) {
  return static_cast<std::size_t>(std::count_if(text.begin(), text.end(), [](char c) {
    return (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  }));
}

std::string padded(const std::string& text, std::size_t width) {
  return text + std::string(width > display_width(text) ? width - display_width(text) : 0, ' ');
}

// One row a parameter: name, default, unit, allowed values, flag; the help beneath it.
void print_text() {
  std::vector<std::array<std::string, 5>> rows{{"parameter", "default", "unit", "allowed", "flag"}};
  for (const auto& p : kTrackerParams) {
    rows.push_back({p.name, p.default_value_text(), p.unit, allowed(p), cli::flag_of(p)});
  }
  std::array<std::size_t, 5> widths{};
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < row.size(); ++c)
      widths[c] = std::max(widths[c], display_width(row[c]));
  }
  for (std::size_t r = 0; r < rows.size(); ++r) {
    std::string line;
    for (std::size_t c = 0; c + 1 < rows[r].size(); ++c) line += padded(rows[r][c], widths[c] + 2);
    std::printf("%s%s\n", line.c_str(), rows[r].back().c_str());
    if (r > 0) std::printf("    %s\n", kTrackerParams[r - 1].help);
  }
}

void print_markdown() {
  std::printf("| parameter | default | unit | allowed | flag | config key | meaning |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (const auto& p : kTrackerParams) {
    const std::string key = cli::config_key_of(p);
    std::printf("| `%s` | %s | %s | %s | `%s` | %s | %s |\n", p.name,
                p.default_value_text().c_str(), p.unit, allowed(p).c_str(), cli::flag_of(p).c_str(),
                key.empty() ? "" : ("`" + key + "`").c_str(), p.help);
  }
}

nlohmann::json bound(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

void print_json() {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& p : kTrackerParams) {
    nlohmann::json entry = {
        {"name", p.name},        {"unit", p.unit},          {"default", p.default_value_text()},
        {"allowed", allowed(p)}, {"flag", cli::flag_of(p)}, {"config_key", cli::config_key_of(p)},
        {"help", p.help}};
    if (p.kind == ParamKind::number) {
      entry["default"] = p.value_in(TrackerParams{});
      entry["min"] = bound(p.min);
      entry["max"] = bound(p.max);
      entry["above_min"] = p.above_min;
      entry["infinity_allowed"] = p.infinity_allowed;
    }
    list.push_back(entry);
  }
  std::printf("%s\n", list.dump(1).c_str());
}

}  // namespace

std::function<int()> add_params_command(CLI::App& app) {
  auto format = std::make_shared<std::string>("text");
  CLI::App* cmd = app.add_subcommand(
      "params", "List the tracker's parameters: default, unit, range, flag and config key");
  cmd->add_option("--format", *format, "text (default), markdown or json")
      ->check(CLI::IsMember({"text", "markdown", "json"}));
  return [format] {
    if (*format == "markdown") {
      print_markdown();
    } else if (*format == "json") {
      print_json();
    } else {
      print_text();
    }
    return 0;
  };
}

}  // namespace imutrack
