#include "cli_values.hpp"

#include "imutrack/bags/log_samples.hpp"
#include "imutrack/logs/option_error.hpp"

#include <cstdio>

#include <algorithm>
#include <cmath>
#include <vector>

#include "imutrack/drivers/protocols/decoder.hpp"
#include "imutrack/logs/column_layout.hpp"
#include "imutrack/logs/csv_numbers.hpp"

namespace imutrack::cli {

namespace {

std::vector<double> parse_numbers(std::string_view option, std::string_view text, char separator,
                                  std::size_t count, std::string_view expected) {
  const auto fail = [&] {
    return UsageError(std::string(option) + ": expected " + std::string(expected) + ", got \"" +
                      std::string(text) + "\"");
  };
  std::vector<double> values;
  std::size_t start = 0;
  for (;;) {
    const std::size_t end = text.find(separator, start);
    std::string_view field = text.substr(start, end - start);
    while (!field.empty() && field.front() == ' ') field.remove_prefix(1);
    while (!field.empty() && field.back() == ' ') field.remove_suffix(1);
    double v = 0.0;
    if (!parse_number(field, v) || !std::isfinite(v)) {
      throw fail();
    }
    values.push_back(v);
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  if (values.size() != count) throw fail();
  return values;
}

}  // namespace

Eigen::Vector3d parse_vector3(std::string_view option, std::string_view text,
                              std::string_view expected) {
  const auto v = parse_numbers(option, text, ',', 3, expected);
  return {v[0], v[1], v[2]};
}

Eigen::Quaterniond parse_quaternion(std::string_view option, std::string_view text) {
  const auto v = parse_numbers(option, text, ',', 4, "a unit quaternion w,x,y,z (scalar first)");
  Eigen::Quaterniond q(v[0], v[1], v[2], v[3]);
  if (std::abs(q.norm() - 1.0) > 1e-6) {
    throw UsageError(std::string(option) + ": expected a unit quaternion w,x,y,z, got \"" +
                     std::string(text) + "\" of norm " + std::to_string(q.norm()));
  }
  return q.normalized();
}

TimeWindow parse_time_window(std::string_view option, std::string_view text) {
  const auto v = parse_numbers(option, text, ':', 2, "a time window T0:T1 in seconds");
  if (!(v[1] > v[0])) {
    throw UsageError(std::string(option) + ": expected T0:T1 with T1 after T0, got \"" +
                     std::string(text) + "\"");
  }
  return {v[0], v[1]};
}

void warn(std::string_view note) {
  if (!note.empty())
    std::fprintf(stderr, "warning: %.*s\n", static_cast<int>(note.size()), note.data());
}

std::string protocol_list() {
  const auto& names = decoder_protocols();
  std::string list;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i) list += i + 1 == names.size() ? " or " : ", ";
    list += names[i];
  }
  return list;
}

CLI::Option* add_protocol_option(CLI::App& cmd, std::string& protocol, const std::string& help) {
  // Shown as TEXT:{xsens,mip,...}, the form CLI11 gives its own sets, which the bash completion
  // (apps/imutrack/imutrack.bash-completion) offers as the option's values.
  std::string choices = "{";
  for (const auto& name : decoder_protocols()) choices += (choices.size() > 1 ? "," : "") + name;
  choices += "}";
  return cmd.add_option("--protocol", protocol, help + ": " + protocol_list())
      ->check(CLI::Validator(
          [](std::string& name) -> std::string {
            const auto& known = decoder_protocols();
            if (std::find(known.begin(), known.end(), name) != known.end()) return {};
            return "unknown protocol \"" + name + "\": expected " + protocol_list();
          },
          choices));
}

CLI::Option* add_columns_option(CLI::App& cmd, std::string& columns, bool ascii_too) {
  std::string help =
      "The log's columns in order, with units, when they are not t_s,gx,gy,gz,... by name: "
      "e.g. t:ms,gx:dps,gy:dps,gz:dps,ax:g,ay:g,az:g; _ skips a column; units " +
      column_unit_words() +
      ". Without it, headers such as timestamp_ms,gyro_x_dps,acc_x_g are recognised";
  if (ascii_too) help += ". With --protocol ascii: the line layout (default: motioncal)";
  return cmd.add_option("--columns", columns, help);
}

std::optional<ColumnLayout> parse_columns_option(const std::string& text) {
  if (text.empty()) return std::nullopt;
  try {
    return parse_column_layout(text);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--columns: ") + e.what());
  }
}

void add_topic_options(CLI::App& cmd, bags::TopicSelection& topics) {
  cmd.add_option("--topic", topics.imu_topic,
                 "A ROS 1 bag's or MCAP file's sensor_msgs/Imu topic (default: its only one)");
  cmd.add_option("--mag-topic", topics.mag_topic,
                 "Its sensor_msgs/MagneticField topic (default: its only one, if any; none: no "
                 "magnetometer)");
}

std::string topic_flag(std::string_view field) {
  if (field == "imu_topic") return "--topic";
  if (field == "mag_topic") return "--mag-topic";
  if (field == "columns") return "--columns";
  return std::string(field);
}

void say_columns(const std::string& log, const std::string& note) {
  if (!note.empty()) std::fprintf(stderr, "%s: columns read as: %s\n", log.c_str(), note.c_str());
}

SampleLog read_log_with_columns(const std::string& log, const std::string& columns,
                                const bags::TopicSelection& topics) {
  const std::optional<ColumnLayout> layout = parse_columns_option(columns);
  SampleLog read;
  try {
    read = bags::load_log_samples(
        log, {layout ? &*layout : nullptr, TimeColumnOrder::Rule::strictly_increasing, topics});
  } catch (const OptionError& e) {
    throw UsageError(e.spelled(topic_flag));
  }
  say_columns(log, read.columns_note);
  warn(read.cut_last_row);
  return read;
}

}  // namespace imutrack::cli
