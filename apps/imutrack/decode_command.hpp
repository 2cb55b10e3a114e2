// `imutrack decode`: a raw capture or binary dump of a protocol → a sample log.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace imutrack {

std::function<int()> add_decode_command(CLI::App& app);

}  // namespace imutrack
