// `imutrack probe PORT`: which protocol and baud rate a device speaks, and what it sends.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace imutrack {

std::function<int()> add_probe_command(CLI::App& app);

}  // namespace imutrack
