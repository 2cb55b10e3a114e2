// The multi-position calibration of Tedaldi, Pretto and Menegatti (ICRA 2014): the sensor rests in
// many orientations, turned by hand between them, and nothing else is needed.
//   1. Static intervals are found (static_intervals.hpp), thresholds learned from the initial rest.
//   2. The accelerometer's bias, scale and misalignment come from the static poses' mean readings,
//      whose norm must be |g| (accel_pose_fit.hpp).
//   3. The gyro bias is the robust mean of the gyro over all static samples (gyro_bias_fit.hpp).
//   4. The gyro's scale and misalignment come from integrating it between consecutive poses so
//      that the measured gravity directions match (gyro_pose_fit.hpp).
// Recording: start with a rest of 10 s or more (Tedaldi et al. use 50 s; it sets the noise level
// the static detection compares against), then 12 or more poses (they use 36–50), each held 2–4 s,
// in orientations that point every axis up and down.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "imutrack/calibration/accel_pose_fit.hpp"
#include "imutrack/calibration/gyro_bias_fit.hpp"
#include "imutrack/calibration/gyro_pose_fit.hpp"
#include "imutrack/calibration/static_intervals.hpp"
#include "imutrack/tracker/imu_sample.hpp"

namespace imutrack {

struct MultiPositionParams {
  double gravity_m_s2 = 9.80665;  ///< local |g|, m/s² (default: standard gravity)
  /// The log is in raw counts: the gyro scale is searched for (unless gyro_scale_guess is set)
  /// and the SI sanity checks are skipped. Default false: SI units, M starts at identity.
  bool raw_counts = false;
  /// Initial guess of the gyro scale, rad/s per raw unit (raw counts only). Default: searched.
  std::optional<double> gyro_scale_guess;
  /// Static detection; initial_rest_s is the rest the log starts with, seconds.
  StaticDetectionParams static_detection{
      .window_s = 0.5, .initial_rest_s = 10.0, .threshold_factor = 6.0, .min_duration_s = 1.0};
  std::size_t min_poses = 9;  ///< fewer static poses is an error; below 12, a warning
};

struct MultiPositionCalibration {
  std::vector<StaticInterval> intervals;  ///< the static poses found, in time order
  AccelPoseFit accel;
  GyroBiasFit gyro_bias;          ///< from all static samples, raw units
  double gyro_scale_guess = 1.0;  ///< what the gyro fit started from, rad/s per raw unit
  GyroPoseFit gyro;
  double max_norm_error_fraction = 0;  ///< max over poses of ||a| − g| / g after the fit
  std::vector<std::string> warnings;   ///< advice: too few poses, poor coverage, no convergence
};

/// Thrown when the log cannot be calibrated; the message says what to record instead.
class CalibrationDataError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Calibrates from a whole log (time increasing, with an accelerometer).
/// on_stage, if set, is told each stage as it begins ("finding the static poses", ...), for a
/// progress line.
MultiPositionCalibration calibrate_multi_position(
    const std::vector<ImuSample>& samples, const MultiPositionParams& params,
    const std::function<void(std::string_view stage)>& on_stage = {});

}  // namespace imutrack
