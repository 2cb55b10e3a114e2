// The daemon built without libsystemd (IMUTRACK_SYSTEMD=OFF): it runs as it does outside systemd,
// with no readiness or watchdog messages and no socket activation.
#include "imutrack/daemon/service_manager.hpp"

namespace imutrack::daemon {

int take_socket_from_service_manager() {
  return -1;
}

ServiceManager::ServiceManager() = default;

void ServiceManager::ready(const std::string&) const {}

void ServiceManager::stopping() const {}

void ServiceManager::keep_alive(double) {}

double ServiceManager::longest_sleep_s() const {
  return 1e300;
}

}  // namespace imutrack::daemon
