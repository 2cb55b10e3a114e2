#include "imutrack/bags/topic_clock.hpp"

namespace imutrack::bags {

std::int64_t TopicClock::time_ns(Topic topic, Stamp stamp, std::uint64_t receive_ns) noexcept {
  const std::uint64_t n = ++messages_[topic];
  if (!switched_) {
    const bool zero = stamp.ns <= 0, back = n > 1 && stamp.ns < last_stamp_ns_[topic];
    if (zero || back) {
      switched_ = true;
      switch_ = Switch{topic, zero, n, messages_[imu] - (topic == imu ? 1 : 0)};
      // Continuous with the last message timed; a log with none yet starts on its receive times.
      offset_ns_ = any_ ? last_time_ns_ - static_cast<std::int64_t>(last_receive_ns_) : 0;
    }
    last_stamp_ns_[topic] = stamp.ns;
  }
  const std::int64_t t = switched_ ? static_cast<std::int64_t>(receive_ns) + offset_ns_ : stamp.ns;
  any_ = true;
  last_time_ns_ = t;
  last_receive_ns_ = receive_ns;
  return t;
}

std::string TopicClock::describe(const std::array<std::string, 2>& names) const {
  if (!switched_) return "the header stamps";
  const std::string why = names[switch_.topic] + "'s message " + std::to_string(switch_.message) +
                          (switch_.zero ? " has a zero stamp" : "'s stamp goes back in time");
  if (receive_times_throughout()) {
    return "the recorder's receive times, not the header stamps (" + why + ")";
  }
  return "the header stamps for " + names[imu] + "'s first " +
         std::to_string(switch_.imu_messages_before) +
         " messages, then the recorder's receive times, continuing from them (" + why + ")";
}

}  // namespace imutrack::bags
