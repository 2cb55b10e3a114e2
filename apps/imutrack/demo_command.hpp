// `imutrack demo`: the first command of the README. An emulated IMU on a pseudo-terminal plays a
// bundled real recording; the daemon runs on that pty exactly as on a real serial port; a client
// connects over TCP and shows a live line (rate, roll/pitch/yaw, bias, status) for a few seconds.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace imutrack {

std::function<int()> add_demo_command(CLI::App& app);

}  // namespace imutrack
