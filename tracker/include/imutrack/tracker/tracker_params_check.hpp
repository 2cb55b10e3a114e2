// The one check of the tracker's parameters, whatever set them: the command line, a config file,
// a calibration file, Python. A value the tracker cannot use is refused with the field's name,
// never taken to turn every estimate into NaN. And the names of the drift correction's numbers,
// the one list that `--drift NAME=VALUE`, the config file's [drift] table and Python's
// attributes all follow.
#pragma once

#include <array>
#include <string>
#include <string_view>

#include "imutrack/tracker/tracker_params.hpp"

namespace imutrack {

struct DriftNumber {
  const char* name;  ///< the field's name: the --drift and [drift] key, the Python attribute
  double DriftCorrectionParams::*field;
};

/// Every number of DriftCorrectionParams, in its declaration order. Each is a time constant, a
/// threshold or an uncertainty: finite and 0 or more (0 where a field gives it a meaning of its
/// own, such as correction_period_s's "every sample").
inline constexpr std::array<DriftNumber, 24> kDriftNumbers{{
    {"tau_accel_s", &DriftCorrectionParams::tau_accel_s},
    {"tau_mag_s", &DriftCorrectionParams::tau_mag_s},
    {"correction_period_s", &DriftCorrectionParams::correction_period_s},
    {"gravity_m_s2", &DriftCorrectionParams::gravity_m_s2},
    {"accel_reject_m_s2", &DriftCorrectionParams::accel_reject_m_s2},
    {"accel_reject_max_s", &DriftCorrectionParams::accel_reject_max_s},
    {"tau_mag_reference_s", &DriftCorrectionParams::tau_mag_reference_s},
    {"mag_norm_reject", &DriftCorrectionParams::mag_norm_reject},
    {"mag_dip_reject_deg", &DriftCorrectionParams::mag_dip_reject_deg},
    {"mag_heading_noise_deg", &DriftCorrectionParams::mag_heading_noise_deg},
    {"gyro_scale_uncertainty", &DriftCorrectionParams::gyro_scale_uncertainty},
    {"tau_mag_test_s", &DriftCorrectionParams::tau_mag_test_s},
    {"mag_undisturbed_min_s", &DriftCorrectionParams::mag_undisturbed_min_s},
    {"mag_reject_max_s", &DriftCorrectionParams::mag_reject_max_s},
    {"rest_gyro_rad_s", &DriftCorrectionParams::rest_gyro_rad_s},
    {"rest_gyro_deviation_rad_s", &DriftCorrectionParams::rest_gyro_deviation_rad_s},
    {"rest_accel_deviation_m_s2", &DriftCorrectionParams::rest_accel_deviation_m_s2},
    {"rest_min_s", &DriftCorrectionParams::rest_min_s},
    {"tau_rest_filter_s", &DriftCorrectionParams::tau_rest_filter_s},
    {"bias_sigma_init_rad_s", &DriftCorrectionParams::bias_sigma_init_rad_s},
    {"bias_random_walk_rad_s_sqrt_s", &DriftCorrectionParams::bias_random_walk_rad_s_sqrt_s},
    {"gyro_noise_floor_rad_s", &DriftCorrectionParams::gyro_noise_floor_rad_s},
    {"tau_motion_bias_s", &DriftCorrectionParams::tau_motion_bias_s},
    {"bias_limit_rad_s", &DriftCorrectionParams::bias_limit_rad_s},
}};

/// The entry of kDriftNumbers called `name`; nullptr if there is none.
const DriftNumber* find_drift_number(std::string_view name);
/// Their names, comma-separated, for a message that lists what is expected.
std::string drift_number_names();

/// Why `value` cannot be the drift number `name`; empty if it can.
std::string why_not_drift_number(std::string_view name, double value);

/// Throws std::invalid_argument naming the first field the tracker cannot use ("max_gap_s:
/// expected a time above 0 s, got -1"; drift numbers as "drift.tau_accel_s: ..."). The Tracker's
/// constructor calls it.
void validate(const DriftCorrectionParams& params);
void validate(const TrackerParams& params);

}  // namespace imutrack
