// When the daemon tries to open its device again. The first attempt is at once; after a failed
// attempt or a lost device the next waits a delay that doubles from kFirstDelay_s up to a cap
// (DaemonConfig::reconnect_max_s), so an unplugged device costs a few attempts a minute, not a
// busy loop, and a replugged one is found within the cap. A success makes the delay the first
// again. Host monotonic seconds throughout.
#pragma once

#include <cstdint>
#include <string>

namespace imutrack::daemon {

class ReconnectSchedule {
 public:
  static constexpr double kFirstDelay_s = 0.1;

  explicit ReconnectSchedule(double max_delay_s) : max_delay_s_(max_delay_s) {}

  /// An attempt is due at now_s.
  bool due(double now_s) const { return now_s >= next_attempt_s_; }
  /// When the next attempt is due.
  double next_attempt_s() const { return next_attempt_s_; }

  /// The attempt at now_s failed with `error`: the next waits the delay, which then doubles.
  /// True when the error is not the one the previous attempt failed with (worth saying).
  bool failed(double now_s, const std::string& error);
  /// The device opened. True when it had been open before (a reconnection, then counted).
  bool connected();
  /// The open device was lost at now_s: the next attempt waits the delay.
  void lost(double now_s) { next_attempt_s_ = now_s + delay_s_; }

  bool ever_connected() const { return ever_connected_; }
  std::uint64_t reconnects() const { return reconnects_; }
  /// Why the last attempt failed; empty once the device opened.
  const std::string& last_error() const { return last_error_; }

 private:
  double max_delay_s_;
  double delay_s_ = kFirstDelay_s;
  double next_attempt_s_ = 0.0;
  std::string last_error_;
  bool ever_connected_ = false;
  std::uint64_t reconnects_ = 0;
};

}  // namespace imutrack::daemon
