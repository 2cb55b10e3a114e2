// `imutrack ports`: the serial ports this machine has.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace imutrack {

std::function<int()> add_ports_command(CLI::App& app);

}  // namespace imutrack
