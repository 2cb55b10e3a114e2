// The device's sample rate as ?DEVICE reports it: samples counted over windows of host time of
// at least kWindow_s, the rate of the last whole window (a second smooths the bursts a USB adapter
// delivers in, and follows a rate change within two).
#pragma once

#include <cstdint>

namespace imutrack::daemon {

class RateMeter {
 public:
  static constexpr double kWindow_s = 1.0;

  /// The first window begins at now_s (host monotonic seconds).
  void start(double now_s) {
    window_start_s_ = now_s;
    window_samples_ = 0;
  }
  /// One sample at now_s; a window that has lasted kWindow_s ends with it.
  void add(double now_s) {
    ++window_samples_;
    if (now_s - window_start_s_ < kWindow_s) return;
    rate_hz_ = static_cast<double>(window_samples_) / (now_s - window_start_s_);
    start(now_s);
  }
  /// Samples per second over the last whole window; 0 before one ended.
  double rate_hz() const { return rate_hz_; }

 private:
  double window_start_s_ = 0.0;
  std::uint64_t window_samples_ = 0;
  double rate_hz_ = 0.0;
};

}  // namespace imutrack::daemon
