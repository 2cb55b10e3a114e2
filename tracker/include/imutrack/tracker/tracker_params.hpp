// Parameters of the tracker: set once, before the first sample. Every field documents its unit and
// default; the defaults are what `imutrack replay` uses unless told otherwise.
#pragma once

#include <Eigen/Geometry>
#include <optional>

#include "imutrack/tracker/drift_correction_params.hpp"
#include "imutrack/tracker/gyro_integrator.hpp"

namespace imutrack {

struct TrackerParams {
  /// What corrects the gyro's drift. Default: automatic, the richest mode the first sample's
  /// readings allow (9D with accel and mag, 6D with accel, else gyro only).
  TrackingMode mode = TrackingMode::automatic;

  /// The correction's time constants, thresholds and bias learning (6D and 9D).
  DriftCorrectionParams drift;

  /// Integration scheme (see gyro_integrator.hpp). Default: first order, the exact exp-map step.
  IntegratorOrder integrator = IntegratorOrder::first;

  /// Gyro bias b, rad/s, in the raw sensor axes. Default: zero. In 6D and 9D the tracker learns
  /// it online, starting from this value.
  Eigen::Vector3d gyro_bias_rad_s = Eigen::Vector3d::Zero();

  /// Gyro correction T (scale and misalignment, unitless): the rate integrated is ω = T (raw − b).
  /// Default: identity.
  Eigen::Matrix3d gyro_matrix = Eigen::Matrix3d::Identity();

  /// Accelerometer bias, in the raw sensor axes and units: the specific force used is
  /// accel_matrix (raw − accel_bias), m/s². Default: zero.
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();

  /// Accelerometer correction (scale and misalignment; for raw counts it carries the unit).
  /// Default: identity.
  Eigen::Matrix3d accel_matrix = Eigen::Matrix3d::Identity();

  /// Magnetometer hard iron, in the raw sensor axes and units: the field used is
  /// mag_matrix (raw − mag_bias) (`imutrack calibrate mag`). Default: zero.
  Eigen::Vector3d mag_bias = Eigen::Vector3d::Zero();

  /// Magnetometer soft iron (symmetric; it keeps the raw unit). Default: identity.
  Eigen::Matrix3d mag_matrix = Eigen::Matrix3d::Identity();

  /// Initial orientation, body → world. Default (nullopt): from the first sample's accelerometer
  /// (gravity direction, yaw 0) when it has one, else identity; in 9D, heading from its
  /// magnetometer (y towards magnetic north).
  std::optional<Eigen::Quaterniond> initial_orientation;

  /// A sample arriving more than this after the previous one (seconds) is not integrated over: its
  /// rate says nothing about the motion during a dropout. It is flagged kStatusGap and the stream
  /// goes on from it. Default 0.5 s: well above the jitter of USB-serial links, well below a
  /// replug.
  double max_gap_s = 0.5;

  /// Readings beyond these bounds (per axis, after calibration) are impossible for any IMU and
  /// are taken for corrupted ones (a line of a protocol without a checksum, a bit flip): a rate
  /// is refused with its sample (kStatusRejectedImplausible, like a non-finite one), a specific
  /// force or field is left unused, so no reading can overflow the state into NaN. The fastest
  /// gyros report about 100 rad/s (6000 °/s), high-g accelerometers 4000 m/s² (400 g), and
  /// magnetometers saturate below 5000 µT (the Earth's field is 25-65 µT): the defaults are ten
  /// times those, rad/s, m/s² and µT.
  double max_rate_rad_s = 1000;
  double max_specific_force_m_s2 = 40000;
  double max_field_uT = 50000;

  /// The gyro's full scale, rad/s per axis, from its datasheet (0: unknown). A reading within
  /// 0.1% of it is at the limit (kStatusGyroSaturated); without it, only flat tops are
  /// (gyro_saturation.hpp).
  double gyro_range_rad_s = 0;
};

}  // namespace imutrack
