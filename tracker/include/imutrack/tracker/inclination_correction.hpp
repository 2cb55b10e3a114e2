// The drift correction's inclination: the specific force is seen in the world frame (R a,
// eq. 2.4), where gravity is constant, and low-passed there (second-order Butterworth, cut-off
// √2/(2π τ_a), so accelerations that come and go are attenuated 40 dB per decade). δ_a = θ û is
// the rotation taking the filtered direction onto +z; û is horizontal, so heading is left alone.
// The filter's state turns with each correction (rotate_small), so it works as if in the gyro's
// own (inertial) frame. While the filtered force's norm is far from |g| (ForceNormTest) the
// accelerometer is not used, for at most accel_reject_max_s.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>

#include "imutrack/tracker/drift_correction_params.hpp"
#include "imutrack/tracker/vector_lowpass.hpp"

namespace imutrack {

/// A specific force (m/s²) whose norm gravity alone cannot give: the sensor accelerates. The
/// norm is the same in every frame, so no error of the estimate can look like an acceleration.
struct ForceNormTest {
  /// (gravity_m_s2 ∓ accel_reject_m_s2)², (m/s²)² (compared squared, to spare a square root).
  double norm2_min = 0, norm2_max = 0;
  explicit ForceNormTest(const DriftCorrectionParams& params);
  bool accelerating(const Eigen::Vector3d& f) const {
    const double n2 = f.squaredNorm();
    return n2 > norm2_max || n2 < norm2_min;
  }
};

struct InclinationState {
  /// The specific force in the world frame, low-passed (τ_a): what the inclination is corrected
  /// towards, and whose norm the rejection compares with gravity.
  VectorLowpass accel_world;
  double rejected_s = 0;  ///< how long accelerometer readings have been rejected, s
  /// The last correction δ_a = θ û, rad (world frame, horizontal): the angle from the filtered
  /// measured up to the estimated one, which the correction closes.
  Eigen::Vector3d correction_rad = Eigen::Vector3d::Zero();
  /// The angle of the last block's mean specific force, in the world frame, from the vertical,
  /// rad: what the accelerometer disagrees with, linear accelerations included (x-io Fusion's
  /// acceleration error). Set whether or not the reading was used.
  double error_rad = 0;
};

class InclinationCorrection {
 public:
  explicit InclinationCorrection(const DriftCorrectionParams& params);

  /// The low-pass's coefficients for a correction interval of interval_s.
  void set_interval(InclinationState& s, double interval_s) const {
    s.accel_world.set_interval(interval_s, tau_accel_s_);
  }
  /// The correction δ_a (world frame, rad) for a block's mean specific force (body frame, m/s²)
  /// over dt_s; zero while the force is rejected, which sets `rejected`.
  Eigen::Vector3d correct(InclinationState& s, const Eigen::Matrix3d& body_to_world,
                          const Eigen::Vector3d& accel, double dt_s, bool& rejected) const;

 private:
  ForceNormTest norm_test_;
  double tau_accel_s_;
  double reject_max_s_;  ///< accel_reject_max_s
};

}  // namespace imutrack
