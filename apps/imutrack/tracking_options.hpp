// The tracker's mode and drift-correction parameters as command-line flags and config-file keys,
// shared by `replay` and `run` so that both spell and check them the same way.
#pragma once

#include <toml++/toml.h>
#include <CLI/CLI.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "imutrack/tracker/tracker_param_table.hpp"
#include "imutrack/tracker/tracker_params.hpp"

namespace imutrack::cli {

/// Where the flags write; `mode` is parsed into params.mode by finish_tracking_options().
struct TrackingOptions {
  TrackerParams* params = nullptr;
  std::string mode = "auto";
  bool no_bias_learning = false;
  std::vector<std::string> drift_settings;  ///< --drift NAME=VALUE, applied by finish_…()
};

/// Adds --mode, the numbers of the parameter table that have a flag of their own (--tau-accel,
/// --tau-mag, --tau-bias, --accel-reject, --mag-reject, --mag-dip-reject, --max-gap, --max-rate,
/// --max-force, --max-field), --no-bias-learning and --drift NAME=VALUE (every other drift
/// number) to cmd, with the table's help and ranges and the defaults options.params holds.
void add_tracking_options(CLI::App& cmd, TrackingOptions& options);
/// --integrator (first or second), the same for replay and run.
CLI::Option* add_integrator_option(CLI::App& cmd, std::string& integrator);

/// The command line's spelling of a parameter of the table (tracker_param_table.hpp): its own
/// flag ("--tau-accel"), or "--drift NAME=VALUE" for the other drift numbers; empty for a
/// parameter the tracking options do not set (mode, bias and matrices have flags of their
/// own: --mode, --bias, --calibration, --init).
std::string flag_of(const TrackerParam& param);
/// The config file's key for it: the flag's name with '_' for '-', or "[drift] NAME".
std::string config_key_of(const TrackerParam& param);

/// Config-file keys of the tracking options that are not plain flags: mode, no_bias_learning
/// and the [drift] table with the parameters' field names (the numbers with a flag of their own
/// are keys like every flag, see config_values.hpp): sets what the command line did not.
/// Returns false for a key that is not a tracking option; throws UsageError for a bad value.
bool apply_tracking_config_key(std::string_view key, const toml::node& value, const CLI::App& cmd,
                               TrackingOptions& options, const std::string& file);

/// Writes the parsed mode (and the bias-learning switch) into the params.
void finish_tracking_options(TrackingOptions& options);

/// "gyro", "6d", "9d" or "auto".
TrackingMode parse_tracking_mode(std::string_view text);

}  // namespace imutrack::cli
