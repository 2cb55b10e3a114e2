// Whether samples meant to be a rest were one. A gyro turning steadily reads like a bias plus
// noise, so a bias fitted to it is the turn's rate (0.2 rad/s fitted as a 200 mrad/s bias, to
// four decimals, with a tiny standard error). What a rest is, is what the tracker's rest detector
// takes for one (DriftCorrectionParams' rest_*), and what no turn can look like:
// - each rate within rest_gyro_deviation of the mean rate, and each specific force within
//   rest_accel_deviation of the mean one, bar a few bumps (the robust fit down-weights those);
// - gravity's direction the same at the end as at the start: a turn about any horizontal axis
//   tilts it, by the mean rate times the duration;
// - when the mean rate, held over the stretch, would turn the sensor noticeably: the field's
//   direction not turned with it (when there is a magnetometer). A turn about the vertical,
//   which gravity cannot see, turns the field as much; a field disturbed at rest (a magnet, a
//   motor) changes too, but not in step with the gyro;
// - without a magnetometer a turn about the vertical cannot be told from a bias, so a mean rate
//   beyond the zero-rate offset today's MEMS gyros specify (±1 to ±5°/s) is taken for a turn
//   (older parts allow up to 20°/s: the caller may accept it all the same).
#pragma once

#include <string>
#include <vector>

#include "imutrack/tracker/imu_sample.hpp"

namespace imutrack {

struct RestCheckParams {
  double gyro_deviation_rad_s = 0.035;  ///< a sample's rate from the mean, rad/s (2°/s)
  double accel_deviation_m_s2 = 0.5;    ///< a sample's specific force from the mean, m/s²
  double most_outside = 0.05;           ///< share of samples that may lie beyond those (bumps)
  /// Gravity's direction, mean of the first tenth against mean of the last, rad: at rest its
  /// means agree to hundredths of a degree; a knock that moved the sensor shows.
  double most_tilt_rad = 0.0175;  ///< 1°
  /// The mean rate times the duration beyond which the field must show no such turn, rad (5°:
  /// a bias of today's MEMS gyros over a few seconds stays under it).
  double least_turn_to_check_rad = 0.087;
  double most_bias_rad_s = 0.087;  ///< the largest zero-rate offset taken for one, rad/s (5°/s)
};

/// Why `samples` (one contiguous stretch, time increasing) is not a rest, in words; empty if it
/// is one.
std::string why_not_at_rest(const std::vector<ImuSample>& samples,
                            const RestCheckParams& params = {});

}  // namespace imutrack
