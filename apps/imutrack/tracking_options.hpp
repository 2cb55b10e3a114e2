// The tracker's mode and drift-correction parameters as command-line flags and config-file keys,
// shared by `replay` and `run` so that both spell and check them the same way.
#pragma once

#include <toml++/toml.h>
#include <CLI/CLI.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "imutrack/tracker/tracker_params.hpp"

namespace imutrack::cli {

/// Where the flags write; `mode` is parsed into params.mode by finish_tracking_options().
struct TrackingOptions {
  TrackerParams* params = nullptr;
  std::string mode = "auto";
  bool no_bias_learning = false;
  std::vector<std::string> drift_settings;  ///< --drift NAME=VALUE, applied by finish_…()
};

/// Adds --mode, --tau-accel, --tau-mag, --tau-bias, --accel-reject, --mag-reject,
/// --mag-dip-reject, --no-bias-learning and --drift NAME=VALUE (every other number of
/// DriftCorrectionParams) to cmd, with the defaults of DriftCorrectionParams.
void add_tracking_options(CLI::App& cmd, TrackingOptions& options);
/// --integrator (first or second), the same for replay and run.
CLI::Option* add_integrator_option(CLI::App& cmd, std::string& integrator);
/// --max-gap, its default the value max_gap_s holds.
CLI::Option* add_max_gap_option(CLI::App& cmd, double& max_gap_s);

/// Config-file keys (the flags' long names with '_' for '-', and a [drift] table with the
/// parameters' field names): sets what the command line did not.
/// Returns false for a key that is not a tracking option; throws UsageError for a bad value.
bool apply_tracking_config_key(std::string_view key, const toml::node& value, const CLI::App& cmd,
                               TrackingOptions& options, const std::string& file);

/// Writes the parsed mode (and the bias-learning switch) into the params.
void finish_tracking_options(TrackingOptions& options);

/// "gyro", "6d", "9d" or "auto".
TrackingMode parse_tracking_mode(std::string_view text);

}  // namespace imutrack::cli
