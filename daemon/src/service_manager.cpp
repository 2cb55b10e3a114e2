#include "imutrack/daemon/service_manager.hpp"

#include <systemd/sd-daemon.h>

#include <cstdint>
#include <cstring>

#include "imutrack/logs/io_error.hpp"

namespace imutrack::daemon {

int take_socket_from_service_manager() {
  // unset_environment: the variables are for this process, not for anything it starts.
  const int n = ::sd_listen_fds(1);
  if (n < 0) throw IoError(std::string("LISTEN_FDS: ") + std::strerror(-n));
  if (n == 0) return -1;
  if (n > 1) {
    throw IoError("LISTEN_FDS: systemd passed " + std::to_string(n) +
                  " sockets; imutrack listens on one (a single ListenStream= in the .socket unit)");
  }
  if (::sd_is_socket(SD_LISTEN_FDS_START, AF_UNSPEC, SOCK_STREAM, 1) <= 0) {
    throw IoError("LISTEN_FDS: the descriptor systemd passed is not a listening stream socket");
  }
  return SD_LISTEN_FDS_START;
}

ServiceManager::ServiceManager() {
  std::uint64_t usec = 0;
  if (::sd_watchdog_enabled(0, &usec) > 0 && usec > 0) {
    watchdog_interval_s_ = 0.5e-6 * static_cast<double>(usec);
  }
}

void ServiceManager::ready(const std::string& status) const {
  ::sd_notifyf(0, "READY=1\nSTATUS=%s", status.c_str());
}

void ServiceManager::stopping() const {
  ::sd_notify(0, "STOPPING=1");
}

void ServiceManager::keep_alive(double now_s) {
  if (watchdog_interval_s_ <= 0 || now_s - last_ping_s_ < watchdog_interval_s_) return;
  ::sd_notify(0, "WATCHDOG=1");
  last_ping_s_ = now_s;
}

double ServiceManager::longest_sleep_s() const {
  return watchdog_interval_s_ > 0 ? watchdog_interval_s_ : 1e300;
}

}  // namespace imutrack::daemon
