// The drift correction's heading: δ_m = k ψ ẑ, ψ the angle of the field's horizontal part from
// +y (the world frame is x east, y magnetic north, z up), about the vertical only, so that the
// magnetometer cannot tilt the estimate. k is the gain of a Kalman filter of two states: the
// heading's error e, whose variance grows by r/τ_m² per second while a block of T seconds measures
// it with variance r/T (still, k settles at T/τ_m, the complementary filter's; after rejected
// readings the field is trusted as much as the gyro has earned); and the gyro's scale error about
// the vertical, ŝ (prior σ gyro_scale_uncertainty): each block turned by θ about the vertical adds
// ŝ θ to the heading error, which is turned back at once, and the variances grow by θ² σ_ŝ² (with
// the covariance between the two); the field's disagreement teaches both.
#pragma once

#include <Eigen/Geometry>

#include "imutrack/tracker/drift_correction_params.hpp"

namespace imutrack {

struct HeadingState {
  /// The heading's variance, rad²: it grows while the sensor turns and while the field is
  /// rejected, and shrinks with every reading used.
  double variance_rad2 = 0;
  /// The gyro's scale error about the world vertical, learned: a fraction of the angle turned,
  /// positive when the gyro reads high. The estimate is turned back by it after every block.
  double scale_error = 0;
  double scale_variance = 0;    ///< its variance (gyro_scale_uncertainty² at first)
  double scale_covariance = 0;  ///< between the heading and it, rad
  double error_rad = 0;         ///< ψ of the last block's mean field, used or checked
};

class HeadingFilter {
 public:
  /// The learned scale error stays within this, a fraction: three times the tolerance of an
  /// uncalibrated consumer gyro (1–3%), so that no long disturbance can run it away.
  static constexpr double kMaxScaleError = 0.1;

  explicit HeadingFilter(const DriftCorrectionParams& params);

  /// The state a stream starts from: the scale error's prior variance.
  HeadingState initial_state() const;
  /// The first heading (align_heading) comes from a single reading: the filter starts as if from
  /// one second's worth of field (variance r), so that the heading is the mean of the readings
  /// so far until it settles at r / τ_m.
  void start(HeadingState& s) const { s.variance_rad2 = noise_density_; }

  /// The prediction over a block that turned by gyro_mean dt_s (rad/s, s): returns the heading ψ
  /// the learned scale error makes the field show, rad.
  double predict(HeadingState& s, const Eigen::Matrix3d& body_to_world,
                 const Eigen::Vector3d& gyro_mean, double dt_s) const;
  /// The update with the field's heading psi (rad) against the predicted one; returns the
  /// correction about the vertical, rad.
  double update(HeadingState& s, double psi, double expected_psi, double dt_s) const;

  /// The field's disagreement after this is no measure of the scale error (a saturated gyro
  /// read the turn short): their covariance is dropped, so the update that follows cannot teach
  /// it.
  static void forget_scale_link(HeadingState& s) { s.scale_covariance = 0; }

  /// What the heading's variance grows by, rad², over `seconds`, besides what the scale state
  /// adds while turning.
  double walk(double seconds) const { return walk_per_s_ * seconds; }
  /// The Kalman gain for a heading of variance `variance` (rad²) measured by `seconds` of field
  /// readings (variance r / seconds). 1 when tau_mag_s is 0.
  double gain(double variance, double seconds) const {
    if (!(walk_per_s_ > 0)) return 1.0;
    return variance * seconds / (variance * seconds + noise_density_);
  }

 private:
  /// r, the field heading's noise density, rad²·s: a block of T seconds measures the heading
  /// with variance r / T (mag_heading_noise_deg² over one second).
  double noise_density_;
  /// The heading's random walk while still, rad²/s: r / τ_mag², so that the Kalman gain settles
  /// at T / τ_mag, the complementary filter's (tau_mag_s ≤ 0: every reading taken whole).
  double walk_per_s_;
  double scale_uncertainty_;  ///< gyro_scale_uncertainty
};

}  // namespace imutrack
