#include "tracking_options.hpp"

#include <array>
#include <cctype>

#include "cli_values.hpp"
#include "imutrack/tracker/tracker_param_table.hpp"

namespace imutrack::cli {

namespace {

// The tracker's numbers that have a flag of their own; every other drift number is set with
// --drift NAME=VALUE. Each flag's help, default and range are the parameter table's.
struct OwnFlag {
  const char* flag;   ///< its config key is the name without "--", '_' for '-'
  const char* param;  ///< the parameter table's name
};

constexpr std::array<OwnFlag, 11> kOwnFlags{{
    {"--tau-accel", "drift.tau_accel_s"},
    {"--tau-mag", "drift.tau_mag_s"},
    {"--tau-bias", "drift.tau_motion_bias_s"},
    {"--accel-reject", "drift.accel_reject_m_s2"},
    {"--mag-reject", "drift.mag_norm_reject"},
    {"--mag-dip-reject", "drift.mag_dip_reject_deg"},
    {"--max-gap", "max_gap_s"},
    {"--max-rate", "max_rate_rad_s"},
    {"--max-force", "max_specific_force_m_s2"},
    {"--max-field", "max_field_uT"},
    {"--gyro-range", "gyro_range_rad_s"},
}};

const TrackerParam& param_of(const OwnFlag& f) {
  return *find_tracker_param(f.param);
}

// The flag that already sets this parameter, if any.
const OwnFlag* flag_for(const TrackerParam& p) {
  for (const auto& f : kOwnFlags) {
    if (f.param == std::string_view(p.name)) return &f;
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

// "expected a finite number of 0 or more, got "-1"": the parameter's range, as a flag says it.
std::string why_not_value(const TrackerParam& p, const std::string& text, double& value) {
  if (CLI::detail::lexical_cast(text, value) && p.why_not(value).empty()) return {};
  return "expected " + p.range_text() + ", got \"" + text + "\"";
}

std::string flag_help(const TrackerParam& p) {
  std::string help(p.help);
  help[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(help[0])));
  return *p.unit ? help + ", " + p.unit : help;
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

// The flag and config key of each parameter that is not a number of the tracking options.
struct OtherSpelling {
  const char* param;
  const char* flag;
  const char* key;
};
constexpr std::array<OtherSpelling, 9> kOtherSpellings{{
    {"mode", "--mode", "mode"},
    {"integrator", "--integrator", "integrator"},
    {"drift.estimate_bias", "--no-bias-learning", "no_bias_learning"},
    {"gyro_bias_rad_s", "--bias", "bias"},
    {"gyro_matrix", "--calibration", "calibration"},
    {"accel_bias", "--calibration", "calibration"},
    {"accel_matrix", "--calibration", "calibration"},
    {"mag_bias", "--calibration", "calibration"},
    {"mag_matrix", "--calibration", "calibration"},
}};

std::string flag_of(const TrackerParam& p) {
  if (const OwnFlag* f = flag_for(p)) return f->flag;
  if (p.drift_number) return "--drift " + std::string(p.field_name()) + "=VALUE";
  for (const auto& o : kOtherSpellings) {
    if (o.param == std::string_view(p.name)) return o.flag;
  }
  return p.name == std::string_view("initial_orientation") ? "--init (replay)" : "";
}

std::string config_key_of(const TrackerParam& p) {
  if (const OwnFlag* f = flag_for(p)) return key_of(f->flag);
  if (p.drift_number) return "[drift] " + std::string(p.field_name());
  for (const auto& o : kOtherSpellings) {
    if (o.param == std::string_view(p.name)) return o.key;
  }
  return "";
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
  for (const auto& f : kOwnFlags) {
    const TrackerParam& p = param_of(f);
    cmd.add_option(f.flag, p.value_in(*o.params), flag_help(p))
        ->check(CLI::Validator(
            [&p](std::string& text) {
              double value = 0;
              return why_not_value(p, text, value);
            },
            "NUMBER"))
        ->default_val(p.value_in(*o.params));
  }
  cmd.add_flag("--no-bias-learning", o.no_bias_learning,
               "Keep the gyro bias fixed in 6d and 9d (default: learn it online)");
  cmd.add_option("--drift", o.drift_settings,
                 "NAME=VALUE (repeatable), e.g. rest_min_s=3: any other drift-correction "
                 "number, NAME one of " +
                     drift_number_names() + " (imutrack params lists their units and defaults)")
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
      const TrackerParam* p = find_drift_number(name.str());
      if (!p) {
        throw UsageError("--config: " + file + ": [drift] has no parameter \"" +
                         std::string(name.str()) + "\" (expected one of " + drift_number_names() +
                         ")");
      }
      if (const OwnFlag* f = flag_for(*p)) {
        throw UsageError("--config: " + file + ": " + p->name + " has its own key, " +
                         key_of(f->flag));
      }
      const auto number = v.value<double>();
      if (!number) throw UsageError("--config: " + file + ": " + p->name + ": expected a number");
      if (const std::string why = p->why_not(*number); !why.empty())
        throw UsageError("--config: " + file + ": " + why);
      p->value_in(*o.params) = *number;  // --drift on the command line comes later and wins
    }
    return true;
  }
  return false;
}

void finish_tracking_options(TrackingOptions& o) {
  o.params->mode = parse_tracking_mode(o.mode);
  for (const std::string& setting : o.drift_settings) {
    const auto eq = setting.find('=');
    const std::string name = setting.substr(0, eq);
    const TrackerParam* p = eq == std::string::npos ? nullptr : find_drift_number(name);
    if (!p) {
      throw UsageError("--drift: expected NAME=VALUE with NAME one of " + drift_number_names() +
                       ", got \"" + setting + "\"");
    }
    if (const OwnFlag* f = flag_for(*p)) {
      throw UsageError("--drift: " + name + " has its own flag, " + f->flag);
    }
    double value = 0;
    if (const std::string why = why_not_value(*p, setting.substr(eq + 1), value); !why.empty())
      throw UsageError("--drift: " + name + ": " + why);
    p->value_in(*o.params) = value;
  }
  if (o.no_bias_learning) o.params->drift.estimate_bias = false;
}

}  // namespace imutrack::cli
