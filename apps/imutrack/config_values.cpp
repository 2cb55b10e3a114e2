#include "config_values.hpp"

#include <filesystem>
#include <system_error>

#include "cli_values.hpp"
#include "imutrack/logs/csv_numbers.hpp"

namespace imutrack::cli {

namespace {

// The text the command line would have carried for this value, or nothing if its type is not
// the flag's.
std::optional<std::string> as_flag_text(const toml::node& value, std::string_view type) {
  if (type.starts_with("INT") || type.starts_with("UINT")) {
    if (const auto v = value.value_exact<int64_t>()) return std::to_string(*v);
    return std::nullopt;
  }
  if (type.starts_with("FLOAT")) {
    if (const auto v = value.value<double>()) return format_shortest(*v);
    return std::nullopt;
  }
  if (const auto v = value.value_exact<std::string>()) return *v;
  if (const toml::array* list = value.as_array(); list && !list->empty()) {
    std::string text;
    for (const toml::node& item : *list) {
      const auto v = item.value<double>();
      if (!v) return std::nullopt;
      text += (text.empty() ? "" : ",") + format_shortest(*v);
    }
    return text;
  }
  return std::nullopt;
}

const char* expected_of(std::string_view type) {
  if (type.starts_with("INT") || type.starts_with("UINT")) return "an integer";
  if (type.starts_with("FLOAT")) return "a number";
  return "a string";
}

}  // namespace

toml::table parse_config_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw UsageError("--config: " + path + ": " +
                     (std::filesystem::exists(path, ec) ? "not a regular file" : "no such file") +
                     ": expected a TOML file");
  }
  try {
    return toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw UsageError("--config: " + path + ":" + std::to_string(e.source().begin.line) + ": " +
                     std::string(e.description()));
  }
}

bool apply_config_value(CLI::App& cmd, const std::string& path, std::string_view key,
                        const toml::node& value) {
  std::string flag = "--" + std::string(key);
  for (char& c : flag) {
    if (c == '_') c = '-';
  }
  CLI::Option* option = cmd.get_option_no_throw(flag);
  if (!option || flag == "--config" || flag == "--help") return false;
  const std::string type = option->get_type_name();
  const std::string where = "--config: " + path + ":" + std::to_string(value.source().begin.line) +
                            ": " + std::string(key);
  const auto text = as_flag_text(value, type);
  if (!text)
    throw UsageError(where + ": expected " + expected_of(type) + ", as " + flag + " takes");
  if (option->count() > 0) return true;  // the command line wins (over a well-typed value)
  try {
    option->add_result(*text);
    option->run_callback();
  } catch (const CLI::Error& e) {
    throw UsageError(where + ": " + e.what());
  }
  return true;
}

}  // namespace imutrack::cli
