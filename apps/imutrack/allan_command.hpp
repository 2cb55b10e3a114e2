// `imutrack allan`: Allan deviation of every gyro and accel axis of a sample log, the fitted
// noise parameters, and their CSV, SVG and Kalibr forms.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace imutrack {

std::function<int()> add_allan_command(CLI::App& app);

}  // namespace imutrack
