// `imutrack capture`: the raw bytes of a serial device into a raw capture.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace imutrack {

std::function<int()> add_capture_command(CLI::App& app);

}  // namespace imutrack
