#include "imutrack/tracker/heading_filter.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace imutrack {

namespace {
constexpr double kDegToRad = std::numbers::pi / 180.0;
}  // namespace

HeadingFilter::HeadingFilter(const DriftCorrectionParams& p)
    // σ² over one second of readings: rad² × 1 s.
    : noise_density_(std::pow(p.mag_heading_noise_deg * kDegToRad, 2)),
      walk_per_s_(p.tau_mag_s > 0 ? noise_density_ / (p.tau_mag_s * p.tau_mag_s) : 0.0),
      scale_uncertainty_(p.gyro_scale_uncertainty) {}

HeadingState HeadingFilter::initial_state() const {
  HeadingState s;
  s.scale_variance = scale_uncertainty_ * scale_uncertainty_;
  return s;
}

double HeadingFilter::predict(HeadingState& s, const Eigen::Matrix3d& body_to_world,
                              const Eigen::Vector3d& gyro_mean, double dt_s) const {
  // A gyro reading (1 + ŝ) times the true rate has turned the estimate by ŝ θ too far about the
  // vertical over a block that turned it by θ, which moves the field's heading ψ by h ŝ, h = −θ
  // (ψ is measured from +y towards +x, against the turn): that is what ψ should show now, and
  // the correction turns it back whatever the field does. The heading's error e and ŝ evolve as
  // e ← e + h ŝ, ŝ ← ŝ: P ← F P Fᵀ + Q with F = [1 h; 0 1].
  const double h = -(body_to_world(2, 0) * gyro_mean.x() + body_to_world(2, 1) * gyro_mean.y() +
                     body_to_world(2, 2) * gyro_mean.z()) *
                   dt_s;  // rad: −θ, θ = (R ω)_z dt the angle turned about the vertical (eq. 2.4)
  const double expected_psi = h * s.scale_error;
  s.variance_rad2 += h * (2 * s.scale_covariance + h * s.scale_variance) + walk(dt_s);
  s.scale_covariance += h * s.scale_variance;
  return expected_psi;
}

double HeadingFilter::update(HeadingState& s, double psi, double expected_psi, double dt_s) const {
  // The field's disagreement beyond what the scale error explains updates both states.
  const double innovation = psi - expected_psi;
  const double k = gain(s.variance_rad2, dt_s);
  // (0 / 0 only with tau_mag_s = 0, a heading taken whole from every reading, not turning)
  const double k_scale = s.variance_rad2 > 0 ? k * s.scale_covariance / s.variance_rad2 : 0.0;
  s.scale_error = std::clamp(s.scale_error + k_scale * innovation, -kMaxScaleError, kMaxScaleError);
  s.scale_variance -= k_scale * s.scale_covariance;
  s.scale_covariance *= 1 - k;
  s.variance_rad2 *= 1 - k;
  return expected_psi + k * innovation;
}

}  // namespace imutrack
