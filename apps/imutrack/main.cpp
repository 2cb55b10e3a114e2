// imutrack: IMU orientation tracking. Each subcommand is added by its own file.
#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>

#include "allan_command.hpp"
#if IMUTRACK_WITH_CALIBRATION
#include "calibrate_command.hpp"
#endif
#include "capture_command.hpp"
#include "cli_values.hpp"
#include "decode_command.hpp"
#include "demo_command.hpp"
#include "emulate_command.hpp"
#include "imutrack/logs/io_error.hpp"
#include "imutrack/logs/output_file.hpp"
#include "imutrack/version.hpp"
#include "params_command.hpp"
#include "ports_command.hpp"
#include "probe_command.hpp"
#include "replay_command.hpp"
#include "run_command.hpp"
#include "topics_command.hpp"
#include "watch_command.hpp"

namespace {

// A replay, decode or calibration stopped by ^C or a TERM leaves no temporary behind (the
// commands that stop cleanly on these signals, run, capture, emulate and demo, set their own).
void remove_temporaries_and_end(int signal_number) {
  imutrack::remove_output_temporaries();
  std::signal(signal_number, SIG_DFL);
  std::raise(signal_number);
}

}  // namespace

namespace imutrack {

// The optional features this executable was built without, for --help's last line.
std::string features_not_built() {
  const std::pair<bool, const char*> features[] = {
      {IMUTRACK_WITH_CALIBRATION, "calibrate (IMUTRACK_CALIBRATION=OFF)"},
      {IMUTRACK_WITH_WEB, "the web view, --http (IMUTRACK_WEB=OFF)"},
      {IMUTRACK_WITH_MQTT, "MQTT, --mqtt (IMUTRACK_MQTT=OFF)"},
      {IMUTRACK_WITH_SYSTEMD, "systemd readiness and socket activation (IMUTRACK_SYSTEMD=OFF)"},
      {IMUTRACK_WITH_BAG_COMPRESSION,
       "compressed bag and MCAP chunks (IMUTRACK_BAG_COMPRESSION=OFF)"},
  };
  std::string missing;
  for (const auto& [built, what] : features) {
    if (!built) missing += (missing.empty() ? "" : ", ") + std::string(what);
  }
  return missing;
}

}  // namespace imutrack

int main(int argc, char** argv) {
  std::signal(SIGINT, remove_temporaries_and_end);
  std::signal(SIGTERM, remove_temporaries_and_end);
  CLI::App app{"imutrack: IMU orientation tracking on S³"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("imutrack ") + imutrack::kVersion);
  std::map<std::string, std::function<int()>> actions;
  actions["replay"] = imutrack::add_replay_command(app);
  actions["decode"] = imutrack::add_decode_command(app);
  actions["emulate"] = imutrack::add_emulate_command(app);
  actions["ports"] = imutrack::add_ports_command(app);
  actions["topics"] = imutrack::add_topics_command(app);
  actions["params"] = imutrack::add_params_command(app);
  actions["probe"] = imutrack::add_probe_command(app);
  actions["capture"] = imutrack::add_capture_command(app);
  actions["run"] = imutrack::add_run_command(app);
  actions["demo"] = imutrack::add_demo_command(app);
  actions["watch"] = imutrack::add_watch_command(app);
  actions["allan"] = imutrack::add_allan_command(app);
#if IMUTRACK_WITH_CALIBRATION
  actions["calibrate"] = imutrack::add_calibrate_command(app);
#endif
  if (const std::string missing = imutrack::features_not_built(); !missing.empty())
    app.footer("Not built in this imutrack: " + missing + ".");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version are "errors" with exit code 0.
    if (e.get_exit_code() == 0) return app.exit(e);
    // Everything else, one line like the other usage errors, naming the subcommand if known.
    const auto subcommands = app.get_subcommands();
    const std::string where =
        subcommands.empty() ? "imutrack" : "imutrack " + subcommands.front()->get_name();
    std::fprintf(stderr, "%s: %s (%s --help lists the options)\n", where.c_str(), e.what(),
                 where.c_str());
    return 2;
  }
  const std::string name = app.get_subcommands().front()->get_name();
  try {
    return actions.at(name)();
  } catch (const std::invalid_argument& e) {  // cli::UsageError, or a library's
    std::fprintf(stderr, "imutrack %s: %s\n", name.c_str(), e.what());
    return 2;
  } catch (const imutrack::IoError& e) {
    std::fprintf(stderr, "imutrack %s: error: %s\n", name.c_str(), e.what());
    return 1;
  } catch (const std::exception& e) {
    // Anything else is a bug or the system (out of memory): still one line and a non-zero exit.
    std::fprintf(stderr, "imutrack %s: internal error: %s\n", name.c_str(), e.what());
    return 1;
  }
}
