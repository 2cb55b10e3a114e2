// The clock a robotics log's samples are read on, decided as its messages come, so that the log
// is read in one pass: the header stamps while both topics' stamps are usable, the recorder's
// receive times from the first stamp that is zero (a driver that never sets them) or goes back
// in time. The switch keeps time continuous: from it on, a message's time is its receive time
// shifted so that it follows the message before by their receive times' difference. A log whose
// stamps are zero from its first message is on its receive times throughout, unshifted.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "imutrack/bags/imu_messages.hpp"

namespace imutrack::bags {

class TopicClock {
 public:
  enum Topic : std::uint8_t { imu = 0, magnetometer = 1 };

  /// The time of a topic's next message, ns since the epoch. No allocation.
  std::int64_t time_ns(Topic topic, Stamp stamp, std::uint64_t receive_ns) noexcept;

  bool on_receive_times() const { return switched_; }
  /// Whether the receive times were taken before any IMU message was timed by its stamp.
  bool receive_times_throughout() const { return switched_ && switch_.imu_messages_before == 0; }
  /// "the header stamps", or which clock and why, naming the topics as names[topic] says.
  std::string describe(const std::array<std::string, 2>& names) const;

 private:
  struct Switch {
    Topic topic = imu;
    bool zero = false;                      ///< a zero stamp, else one back in time
    std::uint64_t message = 0;              ///< the topic's message number, from 1
    std::uint64_t imu_messages_before = 0;  ///< IMU messages timed by their stamps
  };

  std::array<std::uint64_t, 2> messages_{};
  std::array<std::int64_t, 2> last_stamp_ns_{};
  bool switched_ = false;
  Switch switch_;
  std::int64_t offset_ns_ = 0;  ///< added to a receive time once switched
  bool any_ = false;            ///< a message has been timed
  std::int64_t last_time_ns_ = 0;
  std::uint64_t last_receive_ns_ = 0;
};

}  // namespace imutrack::bags
