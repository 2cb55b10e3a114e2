// `imutrack emulate`: an emulated IMU on a pseudo-terminal, playing a sample log.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace imutrack {

std::function<int()> add_emulate_command(CLI::App& app);

}  // namespace imutrack
