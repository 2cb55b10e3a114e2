// The one table of the tracker's parameters: every field of TrackerParams (its drift table's
// included) with its name, unit, allowed range and one line of help. The defaults are not
// written here but read from TrackerParams{}, whose initialisers (tracker_params.hpp,
// drift_correction_params.hpp, with the reasons for each value) are their one source. validate()
// checks the numbers against these ranges; the command line's flags and config keys, Python's
// attributes, `imutrack params` and the docs' table follow this list, and tests hold them to it.
#pragma once

#include <array>
#include <limits>
#include <string>
#include <string_view>

#include "imutrack/tracker/drift_correction.hpp"
#include "imutrack/tracker/tracker_params.hpp"

namespace imutrack {

enum class ParamKind : unsigned char {
  number,      ///< a double, checked against [min, max] (or (min, max] when above_min)
  choice,      ///< an enum spelled by name (mode, integrator)
  boolean,     ///< on or off
  vector3,     ///< three numbers
  matrix3,     ///< a 3×3 matrix
  quaternion,  ///< w, x, y, z, or unset
};

struct TrackerParam {
  static constexpr double kUnbounded = std::numeric_limits<double>::infinity();

  /// The field's name as Python and the docs spell it: "max_gap_s", "drift.tau_accel_s".
  const char* name;
  ParamKind kind;
  const char* unit;  ///< "s", "rad/s", "m/s²", "µT", "°", "" for a fraction or a choice
  const char* help;  ///< one line
  /// Numbers: the field and its allowed range. Exactly one of the two pointers is set.
  double TrackerParams::*number = nullptr;
  double DriftCorrectionParams::*drift_number = nullptr;
  double min = 0;
  double max = kUnbounded;
  bool above_min = false;         ///< the value must exceed min, not equal it
  bool infinity_allowed = false;  ///< +∞ means "no limit" (a bound, a gap that never ends)
  /// The values of a choice, comma-separated; the default of what is not a number, as text.
  const char* choices = "";
  const char* default_text = "";

  bool is_drift() const { return std::string_view(name).starts_with("drift."); }
  /// The name without "drift.": the [drift] key and the --drift NAME.
  std::string_view field_name() const {
    return is_drift() ? std::string_view(name).substr(6) : std::string_view(name);
  }
  double& value_in(TrackerParams& p) const { return number ? p.*number : p.drift.*drift_number; }
  double value_in(const TrackerParams& p) const {
    return number ? p.*number : p.drift.*drift_number;
  }
  /// Why `value` is outside the range, as "NAME: expected …, got …"; empty if it is within.
  std::string why_not(double value) const;
  /// "a number of 0 or more", "a number above 0 s", "a number from 0 to 90 °".
  std::string range_text() const;
  /// The default as text: the number TrackerParams{} holds (shortest form), or default_text.
  std::string default_value_text() const;
};

namespace detail {
constexpr TrackerParam number(const char* name, double TrackerParams::*field, const char* unit,
                              double min, bool above_min, const char* help) {
  return {name, ParamKind::number,        unit,      help, field, nullptr,
          min,  TrackerParam::kUnbounded, above_min, true};
}
constexpr TrackerParam drift(const char* name, double DriftCorrectionParams::*field,
                             const char* unit, const char* help,
                             double max = TrackerParam::kUnbounded, double min = 0,
                             bool above_min = false) {
  return {name, ParamKind::number, unit, help, nullptr, field, min, max, above_min};
}
constexpr TrackerParam other(const char* name, ParamKind kind, const char* unit,
                             const char* default_text, const char* help, const char* choices = "") {
  return {name,  kind,  unit,    help,        nullptr, nullptr, 0, TrackerParam::kUnbounded,
          false, false, choices, default_text};
}
}  // namespace detail

// clang-format off
inline constexpr std::array<TrackerParam, 39> kTrackerParams{{
  detail::other("mode", ParamKind::choice, "", "auto",
      "what corrects the gyro's drift: gyro (nothing), 6d (+ accel), 9d (+ accel and mag), auto "
      "(what the first sample has)", "gyro,6d,9d,auto"),
  detail::other("integrator", ParamKind::choice, "", "first",
      "first: the exact exp-map step per sample; second: with the two-sample coning correction",
      "first,second"),
  detail::other("gyro_bias_rad_s", ParamKind::vector3, "rad/s", "0,0,0",
      "gyro bias b in the raw axes, subtracted: ω = T (raw − b); where 6d and 9d start learning"),
  detail::other("gyro_matrix", ParamKind::matrix3, "", "identity",
      "gyro scale and misalignment T, invertible"),
  detail::other("accel_bias", ParamKind::vector3, "raw", "0,0,0",
      "accelerometer bias in the raw axes and units"),
  detail::other("accel_matrix", ParamKind::matrix3, "", "identity",
      "accelerometer scale and misalignment (for raw counts it carries the unit), invertible"),
  detail::other("mag_bias", ParamKind::vector3, "raw", "0,0,0",
      "magnetometer hard iron in the raw axes and units"),
  detail::other("mag_matrix", ParamKind::matrix3, "", "identity",
      "magnetometer soft iron, invertible"),
  detail::other("initial_orientation", ParamKind::quaternion, "", "from gravity",
      "body → world w,x,y,z; unset: from the first accelerometer reading (and field in 9d)"),
  detail::number("max_gap_s", &TrackerParams::max_gap_s, "s", 0, true,
      "a sample arriving this long after the previous one is not integrated over (a gap)"),
  detail::number("max_rate_rad_s", &TrackerParams::max_rate_rad_s, "rad/s", 0, true,
      "a rate beyond this on any axis is a corrupted reading: the sample is refused"),
  detail::number("max_specific_force_m_s2", &TrackerParams::max_specific_force_m_s2, "m/s²", 0,
      true, "a specific force beyond this on any axis is a corrupted reading: left unused"),
  detail::number("max_field_uT", &TrackerParams::max_field_uT, "µT", 0, true,
      "a field beyond this on any axis is a corrupted reading: left unused"),
  detail::number("gyro_range_rad_s", &TrackerParams::gyro_range_rad_s, "rad/s", 0, false,
      "the gyro's full scale (0: unknown): readings at it are saturated, as flat tops are"),
  detail::other("drift.estimate_bias", ParamKind::boolean, "", "on",
      "learn the gyro bias online, at rest and from the inclination correction while moving"),
  detail::drift("drift.tau_accel_s", &DriftCorrectionParams::tau_accel_s, "s",
      "inclination time constant: the tilt error decays as exp(−t/τ)"),
  detail::drift("drift.tau_mag_s", &DriftCorrectionParams::tau_mag_s, "s",
      "heading time constant, about the world vertical only"),
  detail::drift("drift.correction_period_s", &DriftCorrectionParams::correction_period_s, "s",
      "the correction runs this often, on the readings' means since it last ran (0: every sample)"),
  detail::drift("drift.gravity_m_s2", &DriftCorrectionParams::gravity_m_s2, "m/s²",
      "the norm the accelerometer reads when not accelerating", TrackerParam::kUnbounded, 0, true),
  detail::drift("drift.accel_reject_m_s2", &DriftCorrectionParams::accel_reject_m_s2, "m/s²",
      "the inclination is not corrected while the low-passed force's norm is this far from gravity"),
  detail::drift("drift.accel_reject_max_s", &DriftCorrectionParams::accel_reject_max_s, "s",
      "the accelerometer is rejected for at most this long in a row"),
  detail::drift("drift.tau_mag_reference_s", &DriftCorrectionParams::tau_mag_reference_s, "s",
      "the field's norm and dip are learned with this time constant"),
  detail::drift("drift.mag_norm_reject", &DriftCorrectionParams::mag_norm_reject, "",
      "a field whose norm departs from the learned one by this fraction is not used"),
  detail::drift("drift.mag_dip_reject_deg", &DriftCorrectionParams::mag_dip_reject_deg, "°",
      "... or whose dip departs from the learned one by this much", 90),
  detail::drift("drift.mag_heading_noise_deg", &DriftCorrectionParams::mag_heading_noise_deg, "°",
      "how much the field's heading scatters over one second of readings (1σ)", 180),
  detail::drift("drift.gyro_scale_uncertainty", &DriftCorrectionParams::gyro_scale_uncertainty, "",
      "prior 1σ of the gyro's scale error about the vertical, learned in 9d (0: not learned)",
      HeadingFilter::kMaxScaleError),
  detail::drift("drift.tau_mag_test_s", &DriftCorrectionParams::tau_mag_test_s, "s",
      "the field's norm and dip are tested low-passed over this"),
  detail::drift("drift.mag_undisturbed_min_s", &DriftCorrectionParams::mag_undisturbed_min_s, "s",
      "a rejected field must agree with the reference this long before it is used again"),
  detail::drift("drift.mag_reject_max_s", &DriftCorrectionParams::mag_reject_max_s, "s",
      "a different field that agrees with itself this long while turning becomes the reference"),
  detail::drift("drift.rest_gyro_rad_s", &DriftCorrectionParams::rest_gyro_rad_s, "rad/s",
      "rest: the low-passed rate is below this ..."),
  detail::drift("drift.rest_gyro_deviation_rad_s",
      &DriftCorrectionParams::rest_gyro_deviation_rad_s, "rad/s",
      "... each rate is within this of the low-passed one ..."),
  detail::drift("drift.rest_accel_deviation_m_s2",
      &DriftCorrectionParams::rest_accel_deviation_m_s2, "m/s²",
      "... each specific force is within this of the low-passed one ..."),
  detail::drift("drift.rest_min_s", &DriftCorrectionParams::rest_min_s, "s",
      "... for at least this long"),
  detail::drift("drift.tau_rest_filter_s", &DriftCorrectionParams::tau_rest_filter_s, "s",
      "time constant of the rest detection's low-passes"),
  detail::drift("drift.bias_sigma_init_rad_s", &DriftCorrectionParams::bias_sigma_init_rad_s,
      "rad/s", "initial bias uncertainty (1σ per axis); smaller after a calibration"),
  detail::drift("drift.bias_random_walk_rad_s_sqrt_s",
      &DriftCorrectionParams::bias_random_walk_rad_s_sqrt_s, "rad/s/√s",
      "how fast the bias may wander (random walk)"),
  detail::drift("drift.gyro_noise_floor_rad_s", &DriftCorrectionParams::gyro_noise_floor_rad_s,
      "rad/s", "per-sample gyro noise assumed at rest at least (1σ per axis)"),
  detail::drift("drift.tau_motion_bias_s", &DriftCorrectionParams::tau_motion_bias_s, "s",
      "bias learning from the inclination correction while moving (0: only at rest)"),
  detail::drift("drift.bias_limit_rad_s", &DriftCorrectionParams::bias_limit_rad_s, "rad/s",
      "the learned bias stays this close to where it started, per axis"),
}};
// clang-format on

/// The entry called `name` ("max_gap_s", "drift.tau_accel_s"); nullptr if there is none.
const TrackerParam* find_tracker_param(std::string_view name);
/// The drift number whose field is `field_name` ("tau_accel_s"); nullptr if there is none.
const TrackerParam* find_drift_number(std::string_view field_name);
/// The drift numbers' field names, comma-separated, for a message that lists what is expected.
std::string drift_number_names();

}  // namespace imutrack
