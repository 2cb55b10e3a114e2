// An emulated IMU on a pty and the daemon on it, each in its own thread: the daemon end to end
// with no mocks of its loop. before_run sees the daemon before its loop starts (to add sinks).
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "imutrack/daemon/daemon.hpp"
#include "imutrack/drivers/serial/emulated_imu.hpp"
#include "support/temp_dir.hpp"

namespace imutrack::testing {

struct Rig {
  TempDir dir;
  std::unique_ptr<EmulatedImu> imu;
  std::unique_ptr<daemon::Daemon> daemon;
  std::atomic<bool> stop{false};
  std::thread device, server;

  Rig(EmulatorOptions emulator, std::vector<ImuSample> samples, daemon::DaemonConfig config = {},
      const std::function<void(daemon::Daemon&)>& before_run = {});
  ~Rig();
  void play();  ///< starts the emulated IMU
  const std::string& address() const { return daemon->listen_address(); }
};

}  // namespace imutrack::testing
