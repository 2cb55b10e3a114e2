// What the daemon tells systemd, and what systemd hands it (libsystemd's sd-daemon):
//   * readiness: READY=1 once the listening socket is up and the recordings are open
//     (Type=notify), with a STATUS= line saying where it listens;
//   * the watchdog: WATCHDOG=1 from the event loop at half the unit's WatchdogSec, so a loop that
//     hangs is restarted;
//   * socket activation: a listening socket passed by an imutrack.socket unit (LISTEN_FDS), used
//     instead of binding --listen;
//   * STOPPING=1 on the way out.
// Outside systemd (no NOTIFY_SOCKET, no LISTEN_FDS) every call does nothing.
#pragma once

#include <string>

namespace imutrack::daemon {

/// The one listening socket systemd passed (fd 3), or -1 when none was; more than one is an
/// IoError (the unit should have one ListenStream=). Takes it: a second call returns -1.
int take_socket_from_service_manager();

class ServiceManager {
 public:
  ServiceManager();  ///< reads WATCHDOG_USEC (and WATCHDOG_PID, when set, must be this process)

  void ready(const std::string& status) const;  ///< READY=1 and STATUS=status
  void stopping() const;                        ///< STOPPING=1
  /// WATCHDOG=1 if the watchdog is on and half its interval has passed since the last ping;
  /// now_s on any monotonic clock. Cheap enough to call every round of the loop.
  void keep_alive(double now_s);
  bool watchdog_enabled() const { return watchdog_interval_s_ > 0; }
  /// The longest the loop may sleep between pings, s (a large number without a watchdog).
  double longest_sleep_s() const;

 private:
  double watchdog_interval_s_ = 0.0;  ///< half of WatchdogSec; 0: off
  double last_ping_s_ = -1e300;
};

}  // namespace imutrack::daemon
