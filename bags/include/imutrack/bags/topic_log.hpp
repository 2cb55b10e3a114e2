// A log of topics: a ROS 1 bag or an MCAP file, read as the messages of its topics in the order
// the file holds them. Both formats say each topic's name and message type before its first
// message; topics() grows as they come.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace imutrack::bags {

/// How a topic's messages are serialized: ROS 1's (bags, and MCAP's "ros1"), or ROS 2's CDR.
enum class MessageEncoding : unsigned char { ros1, cdr, other };

struct TopicInfo {
  std::string name;  ///< "/imu"
  std::string type;  ///< "sensor_msgs/Imu" (ROS 1) or "sensor_msgs/msg/Imu" (ROS 2)
  MessageEncoding encoding = MessageEncoding::other;
  std::string encoding_name;  ///< as the file says: "ros1", "cdr", "json", ...
};

/// A topic as a file names it, its encoding told by the encoding's name.
TopicInfo topic_info(std::string_view name, std::string_view type, std::string_view encoding_name);

struct TopicMessage {
  std::uint32_t topic = 0;            ///< index into TopicLog::topics()
  std::uint64_t receive_time_ns = 0;  ///< the recorder's time: bag record time, MCAP log_time
  std::string_view data;              ///< the serialized message: valid until the next call
  std::uint64_t offset = 0;           ///< the record's byte in the file (its chunk's, if in one)
};

class TopicLog {
 public:
  virtual ~TopicLog() = default;
  /// The next message of any topic; false at the file's end. Throws IoError naming the file and
  /// the record's offset.
  virtual bool next(TopicMessage& message) = 0;

  const std::vector<TopicInfo>& topics() const { return topics_; }
  const std::string& path() const { return path_; }
  /// After next() returned false: "file: byte N: ..." where a file its writer never closed (an
  /// MCAP file without its footer, a bag without its index) ends; every message before it was
  /// read. Empty for a file its writer closed.
  const std::string& cut_short() const { return cut_short_; }
  /// "file: byte N": where a message is, for a diagnostic about its contents.
  std::string where(const TopicMessage& message) const;

 protected:
  explicit TopicLog(std::string path) : path_(std::move(path)) {}
  /// The index of the topic of this name and type, added if new (a file may repeat a channel or
  /// connection, and give one topic several).
  std::uint32_t topic_index(std::string_view name, std::string_view type,
                            std::string_view encoding_name);
  void set_cut_short(std::string diagnostic) { cut_short_ = std::move(diagnostic); }

 private:
  std::string path_;
  std::string cut_short_;
  std::vector<TopicInfo> topics_;
};

/// A name from a file as a diagnostic shows it: as it is, or quoted with its control bytes
/// escaped when it has any (an error stays one line, whatever the file holds).
std::string shown(std::string_view name);

/// The formats a log may be in, told by its first bytes.
enum class LogFormat : unsigned char { csv, ros1_bag, mcap };
/// "-" and anything that is neither a bag nor an MCAP (a CSV, plain or gzip) are csv. A file
/// that cannot be opened is csv too: its reader gives the error.
LogFormat sniff_log_format(const std::string& path);
const char* log_format_name(LogFormat format);

/// What a reader checks: every CRC the file has, or not those of a file a first pass checked.
enum class CrcChecks : bool { all, already_done };

/// Opens a bag or an MCAP file (by its first bytes). Throws IoError for one that is neither.
std::unique_ptr<TopicLog> open_topic_log(const std::string& path, CrcChecks crcs = CrcChecks::all);

}  // namespace imutrack::bags
