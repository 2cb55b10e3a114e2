#include "imutrack/daemon/reconnect_schedule.hpp"

#include <algorithm>

namespace imutrack::daemon {

bool ReconnectSchedule::failed(double now_s, const std::string& error) {
  const bool new_error = error != last_error_;
  last_error_ = error;
  next_attempt_s_ = now_s + delay_s_;
  delay_s_ = std::min(delay_s_ * 2, max_delay_s_);
  return new_error;
}

bool ReconnectSchedule::connected() {
  last_error_.clear();
  delay_s_ = kFirstDelay_s;
  const bool again = ever_connected_;
  if (again) ++reconnects_;
  ever_connected_ = true;
  return again;
}

}  // namespace imutrack::daemon
