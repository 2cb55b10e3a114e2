#include "imutrack/bags/topic_statistics.hpp"

#include "imutrack/bags/byte_cursor.hpp"
#include "imutrack/logs/io_error.hpp"

namespace imutrack::bags {

namespace {

constexpr double kNsPerS = 1e9;

Stamp stamp_of(const TopicLog& log, const TopicMessage& m, TopicStatistics& topic) {
  try {
    if (topic.kind == ImuMessageType::imu) {
      ImuMessage imu;
      decode_imu(m.data, topic.info.encoding, imu);
      topic.with_orientation += imu.has_orientation;
      return imu.stamp;
    }
    MagneticFieldMessage mag;
    decode_magnetic_field(m.data, topic.info.encoding, mag);
    return mag.stamp;
  } catch (const CutRecord& e) {
    throw IoError(log.where(m) + ": a " + topic.info.type + " message on " +
                  shown(topic.info.name) + ": " + e.what());
  }
}

void count_stamp(TopicStatistics& topic, Stamp stamp, std::uint64_t n) {
  if (n == 1) topic.first_stamp_ns = stamp.ns;
  if (topic.stamps_unusable.empty()) {
    if (stamp.ns <= 0) {
      topic.stamps_unusable = "message " + std::to_string(n) + " has a zero stamp";
    } else if (n > 1 && stamp.ns < topic.last_stamp_ns) {
      topic.stamps_unusable = "message " + std::to_string(n) + "'s stamp goes back in time";
    }
  }
  topic.last_stamp_ns = stamp.ns;
}

// The topics the log has named since the last call, counted from none.
void add_new_topics(const TopicLog& log, LogContents& contents) {
  for (std::size_t i = contents.topics.size(); i < log.topics().size(); ++i) {
    contents.topics.push_back(uncounted_topic(log.topics()[i]));
  }
}

}  // namespace

TopicStatistics uncounted_topic(TopicInfo info) {
  TopicStatistics topic;
  topic.info = std::move(info);
  // A type imutrack reads, in a serialization it can decode.
  topic.kind = topic.info.encoding == MessageEncoding::other ? ImuMessageType::other
                                                             : imu_message_type(topic.info.type);
  return topic;
}

double TopicStatistics::rate_hz() const {
  if (count < 2) return 0.0;
  const bool by_stamp = kind != ImuMessageType::other && stamps_unusable.empty();
  const double span_ns = by_stamp ? static_cast<double>(last_stamp_ns - first_stamp_ns)
                                  : static_cast<double>(last_receive_ns - first_receive_ns);
  return span_ns > 0 ? static_cast<double>(count - 1) * kNsPerS / span_ns : 0.0;
}

LogContents read_log_contents(const std::string& path) {
  LogContents contents;
  contents.path = path;
  contents.format = sniff_log_format(path);
  const auto log = open_topic_log(path);
  TopicMessage m;
  while (log->next(m)) {
    add_new_topics(*log, contents);
    TopicStatistics& topic = contents.topics[m.topic];
    if (++topic.count == 1) topic.first_receive_ns = m.receive_time_ns;
    topic.last_receive_ns = m.receive_time_ns;
    if (topic.kind != ImuMessageType::other)
      count_stamp(topic, stamp_of(*log, m, topic), topic.count);
  }
  add_new_topics(*log, contents);  // named, but with no message (a connection record alone)
  contents.cut_short = log->cut_short();
  return contents;
}

}  // namespace imutrack::bags
