#include "imutrack/bags/topic_log.hpp"

#include <cstdio>
#include <memory>

#include "imutrack/bags/mcap_records.hpp"
#include "imutrack/logs/io_error.hpp"
#include "mcap_topic_log.hpp"
#include "ros1_bag_topic_log.hpp"

namespace imutrack::bags {

std::string TopicLog::where(const TopicMessage& message) const {
  return path_ + ": byte " + std::to_string(message.offset);
}

std::uint32_t TopicLog::topic_index(std::string_view name, std::string_view type,
                                    std::string_view encoding_name) {
  for (std::uint32_t i = 0; i < topics_.size(); ++i) {
    if (topics_[i].name == name && topics_[i].type == type) return i;
  }
  topics_.push_back(topic_info(name, type, encoding_name));
  return static_cast<std::uint32_t>(topics_.size() - 1);
}

TopicInfo topic_info(std::string_view name, std::string_view type, std::string_view encoding_name) {
  TopicInfo info{std::string(name), std::string(type), MessageEncoding::other,
                 std::string(encoding_name)};
  if (encoding_name == "ros1") info.encoding = MessageEncoding::ros1;
  if (encoding_name == "cdr") info.encoding = MessageEncoding::cdr;
  return info;
}

std::string shown(std::string_view name) {
  for (const char c : name) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) return quote_field(name);
  }
  return std::string(name);
}

LogFormat sniff_log_format(const std::string& path) {
  if (path == "-") return LogFormat::csv;
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"),
                                                             std::fclose);
  if (!file) return LogFormat::csv;
  char start[16] = {};
  const std::size_t n = std::fread(start, 1, sizeof start, file.get());
  const std::string_view head(start, n);
  if (head.starts_with(mcap::kMagic)) return LogFormat::mcap;
  if (head.starts_with(kRos1BagVersionLine)) return LogFormat::ros1_bag;
  return LogFormat::csv;
}

const char* log_format_name(LogFormat format) {
  switch (format) {
    case LogFormat::ros1_bag:
      return "ROS 1 bag";
    case LogFormat::mcap:
      return "MCAP";
    default:
      return "CSV";
  }
}

std::unique_ptr<TopicLog> open_topic_log(const std::string& path, CrcChecks crcs) {
  switch (sniff_log_format(path)) {
    case LogFormat::mcap:
      return std::make_unique<McapTopicLog>(
          path, crcs == CrcChecks::all ? McapReader::Crcs::checked : McapReader::Crcs::trusted);
    case LogFormat::ros1_bag:
      return std::make_unique<Ros1BagTopicLog>(path);
    default:
      refuse_impossible_path(path);
      throw IoError::in_file(path, "neither a ROS 1 bag (#ROSBAG V2.0) nor an MCAP file");
  }
}

}  // namespace imutrack::bags
