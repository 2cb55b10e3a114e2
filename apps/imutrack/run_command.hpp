// `imutrack run`: the daemon next to a serial IMU.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace imutrack {

std::function<int()> add_run_command(CLI::App& app);

}  // namespace imutrack
