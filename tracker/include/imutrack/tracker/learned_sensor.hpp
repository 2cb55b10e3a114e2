// What a tracker learned about its sensor, as opposed to its motion: the gyro bias and how sure
// it is of it, the gyro's noise at rest, and the gyro's scale error about the vertical. These hold
// for the same sensor after a restart (`imutrack run --state-file`), where the orientation and the
// filters' short memories do not: a tracker started from them does not learn its bias again.
#pragma once

#include <Eigen/Core>
#include <string>

#include "imutrack/tracker/tracker.hpp"

namespace imutrack {

struct LearnedSensor {
  /// The gyro bias subtracted, rad/s in the raw sensor axes (the seed plus what was learned).
  Eigen::Vector3d gyro_bias_rad_s = Eigen::Vector3d::Zero();
  double bias_sigma_rad_s = 0;  ///< its uncertainty, rad/s (1σ per axis)
  double gyro_noise_rad_s = 0;  ///< per-sample gyro noise measured at rest, rad/s (1σ per axis)
  /// The gyro's scale error about the world vertical, a fraction of the angle turned (9D), and
  /// its uncertainty.
  double gyro_scale_error = 0;
  double gyro_scale_sigma = 0;
};

/// What `state` has learned about its sensor.
LearnedSensor learned_sensor(const TrackerState& state);

/// Why a tracker made with `params` cannot start from `learned`, naming the field (a value not
/// finite or negative, a bias further from the parameters' gyro_bias_rad_s than
/// drift.bias_limit_rad_s allows, parameters that do not learn the bias); empty if it can.
std::string why_not_start_from(const LearnedSensor& learned, const TrackerParams& params);

/// Sets a tracker that has not had a sample yet to start from what was learned: its bias is
/// subtracted from the first sample on, with the uncertainty learned. Precondition:
/// why_not_start_from(learned, tracker.params()) is empty.
void start_from(Tracker& tracker, const LearnedSensor& learned);

}  // namespace imutrack
