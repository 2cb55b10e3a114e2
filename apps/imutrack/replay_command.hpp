// The command line of `imutrack replay`: options → ReplayOptions → run_replay → a short report.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace imutrack {

/// Adds the `replay` subcommand to app; returns the action to run once parsing succeeded.
std::function<int()> add_replay_command(CLI::App& app);

}  // namespace imutrack
