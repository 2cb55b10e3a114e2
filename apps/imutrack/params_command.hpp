// `imutrack params`: the tracker's parameters as the parameter table has them (name, default,
// unit, range, the flag and config key that set it, one line of help), as text, Markdown (the
// table in docs/replay.md is this output) or JSON.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace imutrack {

std::function<int()> add_params_command(CLI::App& app);

}  // namespace imutrack
