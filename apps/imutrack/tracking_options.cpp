#include "tracking_options.hpp"

#include <array>

#include "cli_values.hpp"
#include "imutrack/tracker/tracker_params_check.hpp"
#include "number_validators.hpp"

namespace imutrack::cli {

namespace {

struct NumericOption {
  const char* flag;  ///< the long flag; its config key is the name without "--"
  double DriftCorrectionParams::*field;
  const char* help;
};

constexpr std::array<NumericOption, 6> kNumericOptions{{
    {"--tau-accel", &DriftCorrectionParams::tau_accel_s,
     "Inclination correction time constant, s (6d, 9d)"},
    {"--tau-mag", &DriftCorrectionParams::tau_mag_s, "Heading correction time constant, s (9d)"},
    {"--tau-bias", &DriftCorrectionParams::tau_motion_bias_s,
     "Time constant of bias learning while moving, s (0: only at rest)"},
    {"--accel-reject", &DriftCorrectionParams::accel_reject_m_s2,
     "Pause the inclination correction while the norm of the specific force, low-passed over "
     "tau-accel, is this far from gravity, m/s^2"},
    {"--mag-reject", &DriftCorrectionParams::mag_norm_reject,
     "Ignore magnetometer readings whose norm departs this fraction from the learned one"},
    {"--mag-dip-reject", &DriftCorrectionParams::mag_dip_reject_deg,
     "... or whose dip angle departs this much from the learned one, degrees"},
}};

// The flag that already sets this field, if any.
const NumericOption* flag_for(const DriftNumber& f) {
  for (const auto& n : kNumericOptions) {
    if (n.field == f.field) return &n;
  }
  return nullptr;
}

std::string key_of(const char* flag) {
  std::string k(flag + 2);
  for (char& c : k) {
    if (c == '-') c = '_';
  }
  return k;
}

}  // namespace

CLI::Option* add_integrator_option(CLI::App& cmd, std::string& integrator) {
  return cmd
      .add_option("--integrator", integrator,
                  "first: the exact exp-map step per sample; second: with the two-sample coning "
                  "correction (docs/replay.md)")
      ->check(CLI::IsMember({"first", "second"}))
      ->default_str("first");
}

CLI::Option* add_max_gap_option(CLI::App& cmd, double& max_gap_s) {
  return cmd
      .add_option("--max-gap", max_gap_s,
                  "Do not integrate over intervals longer than this, seconds")
      ->check(positive_number)
      ->default_val(max_gap_s);
}

TrackingMode parse_tracking_mode(std::string_view text) {
  if (text == "gyro") return TrackingMode::gyro;
  if (text == "6d") return TrackingMode::six_d;
  if (text == "9d") return TrackingMode::nine_d;
  if (text == "auto") return TrackingMode::automatic;
  throw UsageError("--mode: expected gyro, 6d, 9d or auto, got \"" + std::string(text) + "\"");
}

void add_tracking_options(CLI::App& cmd, TrackingOptions& o) {
  cmd.add_option("--mode", o.mode,
                 "gyro (integration only), 6d (+ accel: inclination), 9d (+ mag: heading) or "
                 "auto (the richest the log or device allows)")
      ->check(CLI::IsMember({"gyro", "6d", "9d", "auto"}))
      ->default_str("auto");
  for (const auto& n : kNumericOptions) {
    cmd.add_option(n.flag, o.params->drift.*n.field, n.help)
        ->check(cli::non_negative_number)
        ->default_val(o.params->drift.*n.field);
  }
  cmd.add_flag("--no-bias-learning", o.no_bias_learning,
               "Keep the gyro bias fixed in 6d and 9d (default: learn it online)");
  cmd.add_option("--drift", o.drift_settings,
                 "NAME=VALUE (repeatable), e.g. rest_min_s=3: any other drift-correction "
                 "number, NAME one of " +
                     drift_number_names() + " (docs/replay.md gives their units and defaults)")
      ->take_all()
      ->allow_extra_args(false);
}

bool apply_tracking_config_key(std::string_view key, const toml::node& value, const CLI::App& cmd,
                               TrackingOptions& o, const std::string& file) {
  const auto bad = [&](const char* expected) {
    return UsageError("--config: " + file + ": " + std::string(key) + " must be " + expected);
  };
  if (key == "mode") {
    const auto v = value.value<std::string>();
    if (!v) throw bad("\"gyro\", \"6d\", \"9d\" or \"auto\"");
    if (cmd.count("--mode") == 0) {
      parse_tracking_mode(*v);  // checks it
      o.mode = *v;
    }
    return true;
  }
  if (key == "no_bias_learning") {
    const auto v = value.value<bool>();
    if (!v) throw bad("true or false");
    if (cmd.count("--no-bias-learning") == 0) o.no_bias_learning = *v;
    return true;
  }
  if (key == "drift") {
    const toml::table* table = value.as_table();
    if (!table) throw bad("a table of drift-correction parameters");
    for (auto&& [name, v] : *table) {
      const DriftNumber* f = find_drift_number(name.str());
      if (!f) {
        throw UsageError("--config: " + file + ": [drift] has no parameter \"" +
                         std::string(name.str()) + "\" (expected one of " + drift_number_names() +
                         ")");
      }
      if (const NumericOption* n = flag_for(*f)) {
        throw UsageError("--config: " + file + ": drift." + std::string(name.str()) +
                         " has its own key, " + key_of(n->flag));
      }
      const auto number = v.value<double>();
      if (!number || !is_non_negative(*number)) {
        throw UsageError("--config: " + file + ": drift." + std::string(name.str()) +
                         " must be a non-negative number");
      }
      o.params->drift.*(f->field) = *number;  // --drift on the command line comes later and wins
    }
    return true;
  }
  for (const auto& n : kNumericOptions) {
    if (key != key_of(n.flag)) continue;
    const auto v = value.value<double>();
    if (!v || !is_non_negative(*v)) throw bad("a non-negative number");
    if (cmd.count(n.flag) == 0) o.params->drift.*n.field = *v;
    return true;
  }
  return false;
}

void finish_tracking_options(TrackingOptions& o) {
  o.params->mode = parse_tracking_mode(o.mode);
  for (const std::string& setting : o.drift_settings) {
    const auto eq = setting.find('=');
    const std::string name = setting.substr(0, eq);
    const DriftNumber* f = eq == std::string::npos ? nullptr : find_drift_number(name);
    if (!f) {
      throw UsageError("--drift: expected NAME=VALUE with NAME one of " + drift_number_names() +
                       ", got \"" + setting + "\"");
    }
    if (const NumericOption* n = flag_for(*f)) {
      throw UsageError("--drift: " + name + " has its own flag, " + n->flag);
    }
    const std::string text = setting.substr(eq + 1);
    double v = 0;
    if (!parse_non_negative(text, v)) {
      throw UsageError("--drift: " + name + ": expected a number of 0 or more, got \"" + text +
                       "\"");
    }
    o.params->drift.*(f->field) = v;
  }
  if (o.no_bias_learning) o.params->drift.estimate_bias = false;
}

}  // namespace imutrack::cli
