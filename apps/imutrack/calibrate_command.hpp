// `imutrack calibrate …`: calibrations fitted from recorded logs, written as calibration files.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace imutrack {

std::function<int()> add_calibrate_command(CLI::App& app);

}  // namespace imutrack
