// What a bag or MCAP file holds, topic by topic: one pass over every message. `imutrack topics`
// prints it; the sample source takes its topics from it when the file has no index
// (log_index.hpp).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "imutrack/bags/imu_messages.hpp"
#include "imutrack/bags/topic_log.hpp"

namespace imutrack::bags {

struct TopicStatistics {
  TopicInfo info;
  ImuMessageType kind = ImuMessageType::other;
  std::uint64_t count = 0;
  std::uint64_t first_receive_ns = 0, last_receive_ns = 0;
  /// Imu and MagneticField topics only: their header stamps.
  std::int64_t first_stamp_ns = 0, last_stamp_ns = 0;
  /// Why the stamps cannot be the sample times (empty when they can): a zero stamp, or one
  /// before the stamp of the message before it.
  std::string stamps_unusable;
  /// Imu topics: how many messages carry an orientation (REP 145: covariance[0] != -1).
  std::uint64_t with_orientation = 0;

  /// Messages per second over the topic's span: by stamp when usable, else by receive time.
  double rate_hz() const;
};

/// A topic with nothing counted yet, of the kind its type and encoding make it.
TopicStatistics uncounted_topic(TopicInfo info);

struct LogContents {
  std::string path;
  LogFormat format = LogFormat::csv;
  std::vector<TopicStatistics> topics;  ///< in the order the file first names them
  /// false: the counts are not known (an MCAP summary without statistics, read_log_index)
  bool counted = true;
  std::string cut_short;  ///< where a file its writer never closed ends (TopicLog::cut_short)
};

/// Every message of the file, counted. Throws IoError as the readers do, and for an Imu or
/// MagneticField message that does not decode (naming the file and the record's offset).
LogContents read_log_contents(const std::string& path);

}  // namespace imutrack::bags
