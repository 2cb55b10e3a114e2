// `imutrack probe PORT`: which protocol and baud rate a device speaks, and what it sends. `run`
// without --protocol probes its device the same way.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

#include "imutrack/drivers/serial/port_probe.hpp"

namespace imutrack {

std::function<int()> add_probe_command(CLI::App& app);

namespace cli {

/// Probes device at the usual rates, a second each, saying on a terminal which rate it listens
/// at. Throws IoError if it cannot be opened.
PortProbe probe_with_progress(const std::string& device, const std::vector<int>& bauds,
                              double seconds);
/// What was found, as `probe` prints it ("PORT: PROTOCOL at BAUD baud ...", then the run line).
std::string probe_report(const std::string& device, const PortProbe& probe);
/// Why nothing was recognised, in one line.
std::string nothing_recognised(const std::string& device, const PortProbe& probe);

}  // namespace cli
}  // namespace imutrack
