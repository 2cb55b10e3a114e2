// The magnetometer readings read ahead of the IMU sample they go with: a fixed ring, so that the
// per-sample path does not allocate. Readings come in time order; when more wait than it holds
// (a magnetometer far faster than its IMU), the oldest go, as a later reading would replace them.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "imutrack/bags/imu_messages.hpp"

namespace imutrack::bags {

class PendingMagReadings {
 public:
  void push(const MagneticFieldMessage& reading) {
    if (size_ == kCapacity) pop();
    ring_[(first_ + size_) % kCapacity] = reading;
    ++size_;
  }
  /// The latest reading stamped at or before t_ns, with the ones before it dropped.
  std::optional<MagneticFieldMessage> take_latest_until(std::int64_t t_ns) {
    std::optional<MagneticFieldMessage> latest;
    while (size_ > 0 && ring_[first_].stamp.ns <= t_ns) latest = pop();
    return latest;
  }

 private:
  static constexpr std::size_t kCapacity = 64;
  MagneticFieldMessage pop() {
    const MagneticFieldMessage r = ring_[first_];
    first_ = (first_ + 1) % kCapacity;
    --size_;
    return r;
  }
  std::array<MagneticFieldMessage, kCapacity> ring_{};
  std::size_t first_ = 0, size_ = 0;
};

}  // namespace imutrack::bags
