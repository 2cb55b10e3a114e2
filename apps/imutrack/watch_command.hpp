// `imutrack watch [ADDR]`: a terminal client of a running daemon, as gpsd's cgps is of gpsd. It
// shows the live orientation, the rates, the flags in words and the device's state, redrawn in
// place on a terminal (one block after another when the output is not one); --json passes the
// daemon's lines through, as gpspipe does. It follows the daemon through restarts.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace imutrack {

std::function<int()> add_watch_command(CLI::App& app);

}  // namespace imutrack
