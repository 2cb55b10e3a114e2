#include "imutrack/tracker/drift_correction.hpp"

#include <cmath>

#include "fixed_size_products.hpp"
#include "imutrack/tracker/correction_interval.hpp"
#include "imutrack/tracker/estimate.hpp"
#include "imutrack/tracker/s3.hpp"
#include "small_angles.hpp"

namespace imutrack {

DriftCorrection::DriftCorrection(const DriftCorrectionParams& params,
                                 const Eigen::Matrix3d& gyro_matrix_inverse)
    : params_(params),
      rest_(params),
      bias_(params),
      inclination_(params),
      mag_reference_(params),
      heading_(params),
      gyro_matrix_inverse_(gyro_matrix_inverse),
      gyro_matrix_is_identity_(gyro_matrix_inverse == Eigen::Matrix3d::Identity()) {
  state_.rest = rest_.initial_state();
  state_.bias = bias_.initial_state();
  state_.heading = heading_.initial_state();
}

void DriftCorrection::set_state(const DriftCorrectionState& state) {
  state_ = state;
  if (state.gains_interval_s > 0) set_interval(state.gains_interval_s);
}

void DriftCorrection::set_interval(double interval_s) {
  rest_.set_interval(interval_s);
  mag_reference_.set_interval(interval_s);
}

Eigen::Quaterniond DriftCorrection::align_heading(const Eigen::Quaterniond& q,
                                                  const Eigen::Vector3d& mag) {
  const Eigen::Vector3d m = s3::rotate(q, mag);
  if (!m.allFinite() || !(m.x() * m.x() + m.y() * m.y() > 0)) return q;
  const double psi = std::atan2(m.x(), m.y());
  return s3::compose(s3::exp_half<double>(Eigen::Vector3d(0, 0, psi / 2)), q);
}

Eigen::Vector3d DriftCorrection::mag_correction(const Eigen::Matrix3d& body_to_world,
                                                const Eigen::Vector3d& mag,
                                                const Eigen::Vector3d& gyro_mean, double dt,
                                                std::uint32_t& events) {
  const Eigen::Vector3d m = detail::times(body_to_world, mag);
  const double norm = mag.norm();
  if (!(m.x() * m.x() + m.y() * m.y() > 0))
    return Eigen::Vector3d::Zero();  // a vertical field has no heading in it
  const double sin_dip = -m.z() / norm;
  const double psi = detail::small_angle_atan2(m.x(), m.y());
  auto& s = state_;
  s.heading.error_rad = psi;
  if (!s.mag_reference.valid) {
    MagneticReference::start(s.mag_reference, norm, sin_dip);
    heading_.start(s.heading);
  }
  const double expected_psi = heading_.predict(s.heading, body_to_world, gyro_mean, dt);
  // A rejected block is corrected by what the scale error explains alone.
  if (!mag_reference_.usable(s.mag_reference, norm, sin_dip, gyro_mean, dt, s.flags, events)) {
    return {0, 0, expected_psi};
  }
  return {0, 0, heading_.update(s.heading, psi, expected_psi, dt)};
}

std::uint32_t DriftCorrection::correct(Eigen::Quaterniond& q, const Eigen::Vector3d& bias_seed_raw,
                                       Eigen::Vector3d& bias_raw) {
  auto& s = state_;
  const CorrectionBlock& block = s.block;
  const double dt = block.duration_s;
  if (!interval_fits(dt, s.gains_interval_s)) [[unlikely]] {
    set_interval(dt);
    inclination_.set_interval(s.inclination, dt);
    s.gains_interval_s = dt;
  }
  s.flags = 0;
  std::uint32_t events = 0;
  // The block's means (accel and mag: in the body frame of its last sample).
  const bool has_accel = block.accel_samples > 0, has_mag = block.mag_samples > 0;
  const Eigen::Vector3d gyro_mean = block.gyro_sum_rad_s / block.samples;
  const Eigen::Vector3d accel_mean =
      has_accel ? Eigen::Vector3d(block.accel_sum_m_s2 / block.accel_samples) : Eigen::Vector3d();
  const Eigen::Vector3d mag_mean =
      has_mag ? Eigen::Vector3d(block.mag_sum_uT / block.mag_samples) : Eigen::Vector3d();
  rest_.update(s.rest, block, gyro_mean, has_accel ? &accel_mean : nullptr);
  if (s.rest.at_rest) s.flags |= kStatusAtRest;
  if (block.gyro_saturated) [[unlikely]]
    account_for_saturation();

  // One rotation matrix serves every rotation of the block (eq. 2.4 as R v). R⁻¹ δ below is the
  // same before and after the correction, which turns about δ itself.
  const Eigen::Matrix3d body_to_world = q.toRotationMatrix();
  Eigen::Vector3d delta = Eigen::Vector3d::Zero();  // world-frame rotation vector, rad
  if (has_accel) {
    bool rejected = false;
    delta += inclination_.correct(s.inclination, body_to_world, accel_mean, dt, rejected);
    if (rejected) s.flags |= kStatusAccelRejected;
  }
  if (has_mag) delta += mag_correction(body_to_world, mag_mean, gyro_mean, dt, events);
  q = s3::compose(detail::small_rotation(0.5 * delta), q);  // exp(δ/2) ⊗ q (eq. 2.7)
  // The filtered specific force turns with the world frame's correction (δ is tens of µrad:
  // to first order, v ← v + δ × v).
  if (s.inclination.accel_world.started) s.inclination.accel_world.rotate_small(delta);

  // A clipped rate is no measure of the bias: the inclination's correction after it is the cut's
  // loss, not the bias's.
  if (params_.estimate_bias && !block.gyro_saturated) {
    bias_.learn(s.bias, s.rest, body_to_world, delta, block, gyro_mean,
                (s.flags & kStatusAccelRejected) != 0);
    // Uncalibrated and bias-only calibrated gyros (the usual case) skip the product.
    bias_raw = bias_seed_raw + (gyro_matrix_is_identity_
                                    ? s.bias.offset_rad_s
                                    : detail::times(gyro_matrix_inverse_, s.bias.offset_rad_s));
  }
  s.flags |= heading_uncertain();
  s.block.clear();
  return events;
}

// The rotation a cut hid is unknown. In 9D the field measures the heading that it moved, but is
// no measure of the gyro's scale: a turn the gyro read short because it was cut would teach a
// scale error (their covariance is dropped, so the updates after it cannot). In 6D nothing
// measures the heading again.
void DriftCorrection::account_for_saturation() {
  auto& s = state_;
  if (s.mag_reference.valid) {
    heading_.forget_scale_link(s.heading);
  } else {
    s.heading_unknown = true;
  }
}

std::uint32_t DriftCorrection::heading_uncertain() const {
  const auto& s = state_;
  return s.heading_unknown && !s.mag_reference.valid ? std::uint32_t{kStatusHeadingUncertain} : 0u;
}

}  // namespace imutrack
