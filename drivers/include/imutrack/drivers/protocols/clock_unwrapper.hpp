// Unrolls a device counter that wraps at 2^Bits (Xsens' 16-bit PacketCounter, 32-bit
// SampleTimeFine) into a 64-bit count. Each reading moves the count by its signed difference from
// the previous one, modulo 2^Bits: a wrap reads as a small step forward, and a message a little out
// of order (real Xsens streams have them) as a small step back, not as a wrap.
#pragma once

#include <cstdint>

namespace imutrack {

template <unsigned Bits>
class ClockUnwrapper {
 public:
  std::uint64_t unwrap(std::uint64_t raw) {
    constexpr std::uint64_t kPeriod = std::uint64_t{1} << Bits;
    if (!has_last_) {
      has_last_ = true;
      last_raw_ = raw;
      count_ = static_cast<std::int64_t>(raw);
      return raw;
    }
    std::int64_t step = static_cast<std::int64_t>((raw - last_raw_) & (kPeriod - 1));
    if (step >= static_cast<std::int64_t>(kPeriod / 2)) step -= static_cast<std::int64_t>(kPeriod);
    last_raw_ = raw;
    count_ += step;
    return static_cast<std::uint64_t>(count_);
  }

 private:
  std::uint64_t last_raw_ = 0;
  std::int64_t count_ = 0;
  bool has_last_ = false;
};

}  // namespace imutrack
