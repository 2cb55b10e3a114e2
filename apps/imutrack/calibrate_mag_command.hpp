// `imutrack calibrate mag LOG`: the magnetometer's hard and soft iron from a log of turns
// (calibration/mag_fit.hpp), into the calibration file's mag section.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <utility>

namespace imutrack {

/// Adds the subcommand to `calibrate`; the returned action runs it (when `calibrate mag` was
/// given: see the returned command's parsed()).
std::pair<CLI::App*, std::function<int()>> add_calibrate_mag_command(CLI::App& calibrate);

}  // namespace imutrack
