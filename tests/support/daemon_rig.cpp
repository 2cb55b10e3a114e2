#include "support/daemon_rig.hpp"

#include <spdlog/spdlog.h>

namespace imutrack::testing {

Rig::Rig(EmulatorOptions emulator, std::vector<ImuSample> samples, daemon::DaemonConfig config,
         const std::function<void(daemon::Daemon&)>& before_run) {
  spdlog::set_level(spdlog::level::warn);
  emulator.link_path = dir.file("imu");
  imu = std::make_unique<EmulatedImu>(emulator, std::move(samples));
  config.device = emulator.link_path;
  config.protocol = emulator.protocol;
  if (config.listen == daemon::DaemonConfig{}.listen) config.listen = "127.0.0.1:0";
  daemon = std::make_unique<daemon::Daemon>(config);
  if (before_run) before_run(*daemon);
  server = std::thread([this] { daemon->run(); });
}

void Rig::play() {
  device = std::thread([this] { imu->run(stop); });
}

Rig::~Rig() {
  stop = true;
  daemon->stop();
  if (device.joinable()) device.join();
  if (server.joinable()) server.join();
}

}  // namespace imutrack::testing
