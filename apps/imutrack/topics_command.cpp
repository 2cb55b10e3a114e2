#include "topics_command.hpp"

#include <cstdio>
#include <memory>
#include <string>

#include "cli_values.hpp"
#include "imutrack/bags/topic_statistics.hpp"
#include "imutrack/logs/io_error.hpp"

namespace imutrack {

namespace {

// What imutrack does with a topic of this kind, and what a user should know of its clock.
std::string remark(const bags::TopicStatistics& t) {
  std::string r;
  if (t.kind == bags::ImuMessageType::imu) r = "samples";
  if (t.kind == bags::ImuMessageType::magnetic_field) r = "magnetometer";
  if (t.kind != bags::ImuMessageType::other && !t.stamps_unusable.empty()) {
    r += "; receive times (" + t.stamps_unusable + ")";
  }
  if (t.with_orientation > 0) r += "; orientation in " + std::to_string(t.with_orientation);
  return r.empty() ? "-" : r;
}

}  // namespace

std::function<int()> add_topics_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "topics", "List what a ROS 1 bag or MCAP file holds: each topic's type, count and rate");
  auto log = std::make_shared<std::string>();
  cmd->add_option("LOG", *log, "a ROS 1 bag (.bag) or an MCAP file (.mcap)")->required();
  return [log]() {
    const bags::LogContents contents = bags::read_log_contents(*log);
    std::printf("%s: %s, %zu topics\n", log->c_str(), bags::log_format_name(contents.format),
                contents.topics.size());
    std::printf("%-24s %-36s %-8s %10s %10s  %s\n", "topic", "type", "encoding", "messages",
                "rate_Hz", "read as");
    for (const bags::TopicStatistics& t : contents.topics) {
      std::printf("%-24s %-36s %-8s %10llu %10.3f  %s\n", t.info.name.c_str(), t.info.type.c_str(),
                  t.info.encoding_name.c_str(), static_cast<unsigned long long>(t.count),
                  t.rate_hz(), remark(t).c_str());
    }
    cli::warn(contents.cut_short);
    return 0;
  };
}

}  // namespace imutrack
