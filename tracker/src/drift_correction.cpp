#include "imutrack/tracker/drift_correction.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "fixed_size_products.hpp"
#include "imutrack/tracker/estimate.hpp"
#include "imutrack/tracker/s3.hpp"
#include "lowpass_gain.hpp"

namespace imutrack {

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// atan2 with a series for the small angles the heading and inclination errors almost always are
// (|y| ≤ x/4: the first term left out, t¹¹/11, is below 1e-7 rad), libm (a hundred instructions,
// a tenth of the correction) otherwise.
double small_angle_atan2(double y, double x) {
  if (x > 0 && std::abs(y) <= 0.25 * x) [[likely]] {
    const double t = y / x, t2 = t * t;
    return t * (1 + t2 * (-1.0 / 3 + t2 * (1.0 / 5 + t2 * (-1.0 / 7 + t2 * (1.0 / 9)))));
  }
  return std::atan2(y, x);
}

// exp(v) (eq. 2.7) for the corrections' half-angle vectors, tens of micro-radians once converged:
// below |v|² = 1e-8 the first terms left out of cos and sin/θ, θ⁴/24 and θ⁴/120, are under half
// an ulp of 1, so two terms are exact to rounding.
[[gnu::always_inline]] inline Eigen::Quaterniond small_rotation(const Eigen::Vector3d& v) {
  const double t2 = v.squaredNorm();
  if (t2 < 1e-8) [[likely]] {
    const double sinc = 1 - t2 * (1.0 / 6);
    return Eigen::Quaterniond(1 - t2 * 0.5, sinc * v.x(), sinc * v.y(), sinc * v.z());
  }
  return s3::exp_half<double>(v);
}

}  // namespace

DriftCorrectionCoefficients::DriftCorrectionCoefficients(const DriftCorrectionParams& p)
    : accel_norm2_min(std::pow(std::max(p.gravity_m_s2 - p.accel_reject_m_s2, 0.0), 2)),
      accel_norm2_max(std::pow(p.gravity_m_s2 + p.accel_reject_m_s2, 2)),
      sin_dip_reject(std::sin(p.mag_dip_reject_deg * kDegToRad)),
      motion_bias_rate_hz(p.tau_motion_bias_s > 0 ? 1 / p.tau_motion_bias_s : 0.0),
      // σ² over one second of readings: rad² × 1 s.
      heading_noise_density(std::pow(p.mag_heading_noise_deg * kDegToRad, 2)),
      heading_walk_per_s(p.tau_mag_s > 0 ? heading_noise_density / (p.tau_mag_s * p.tau_mag_s)
                                         : 0.0) {}

void DriftCorrectionCoefficients::set_interval(const DriftCorrectionParams& p, double interval_s) {
  rest_filter_gain = detail::lowpass_gain(interval_s, p.tau_rest_filter_s);
  mag_reference_gain = detail::lowpass_gain(interval_s, p.tau_mag_reference_s);
  mag_test_gain = detail::lowpass_gain(interval_s, p.tau_mag_test_s);
}

DriftCorrection::DriftCorrection(const DriftCorrectionParams& params,
                                 const Eigen::Matrix3d& gyro_matrix_inverse)
    : params_(params),
      coefficients_(params),
      gyro_matrix_inverse_(gyro_matrix_inverse),
      gyro_matrix_is_identity_(gyro_matrix_inverse == Eigen::Matrix3d::Identity()),
      rest_gyro2_(params.rest_gyro_rad_s * params.rest_gyro_rad_s),
      rest_gyro_deviation2_(params.rest_gyro_deviation_rad_s * params.rest_gyro_deviation_rad_s),
      rest_accel_deviation2_(params.rest_accel_deviation_m_s2 * params.rest_accel_deviation_m_s2) {
  state_.bias_variance = params.bias_sigma_init_rad_s * params.bias_sigma_init_rad_s;
  state_.gyro_noise_variance = params.gyro_noise_floor_rad_s * params.gyro_noise_floor_rad_s;
  state_.heading_scale_variance = params.gyro_scale_uncertainty * params.gyro_scale_uncertainty;
}

void DriftCorrection::set_state(const DriftCorrectionState& state) {
  state_ = state;
  coefficients_ = DriftCorrectionCoefficients(params_);
  if (state.gains_interval_s > 0) coefficients_.set_interval(params_, state.gains_interval_s);
}

Eigen::Quaterniond DriftCorrection::align_heading(const Eigen::Quaterniond& q,
                                                  const Eigen::Vector3d& mag) {
  const Eigen::Vector3d m = s3::rotate(q, mag);
  if (!m.allFinite() || !(m.x() * m.x() + m.y() * m.y() > 0)) return q;
  const double psi = std::atan2(m.x(), m.y());
  return s3::compose(s3::exp_half<double>(Eigen::Vector3d(0, 0, psi / 2)), q);
}

void DriftCorrection::start_filters(const Eigen::Vector3d& omega, const Eigen::Vector3d* accel) {
  state_.gyro_lowpass_rad_s = omega;
  if (accel) state_.accel_lowpass_m_s2 = *accel;
  state_.filters_started = true;
}

void DriftCorrection::detect_rest(const CorrectionBlock& block, const Eigen::Vector3d& gyro_mean,
                                  const Eigen::Vector3d* accel_mean) {
  auto& s = state_;
  const double k = coefficients_.rest_filter_gain;
  s.gyro_lowpass_rad_s += k * (gyro_mean - s.gyro_lowpass_rad_s);
  bool steady = block.steady && s.gyro_lowpass_rad_s.squaredNorm() <
                                    params_.rest_gyro_rad_s * params_.rest_gyro_rad_s;
  if (accel_mean) s.accel_lowpass_m_s2 += k * (*accel_mean - s.accel_lowpass_m_s2);
  if (steady && s.steady_s == 0 && accel_mean) {
    s.rest_up_measured = s.accel_lowpass_m_s2.normalized();
    s.rest_up_predicted = s.rest_up_measured;
  } else if (steady) {
    // A body-frame vector that is fixed in the world turns as dv/dt = v × ω.
    s.rest_up_predicted += s.rest_up_predicted.cross(gyro_mean) * block.duration_s;
  }
  s.steady_s = steady ? s.steady_s + block.duration_s : 0.0;
  s.at_rest = s.steady_s >= params_.rest_min_s;
  if (s.at_rest) {
    // The noise around the low-passed rate: what a single rate says about the bias.
    const double floor2 = params_.gyro_noise_floor_rad_s * params_.gyro_noise_floor_rad_s;
    const double per_axis = block.gyro_deviation2_sum / (3.0 * block.samples);
    s.gyro_noise_variance += k * (std::max(per_axis, floor2) - s.gyro_noise_variance);
  }
}

Eigen::Vector3d DriftCorrection::accel_correction(const Eigen::Matrix3d& body_to_world,
                                                  const Eigen::Vector3d& accel, double dt) {
  const Eigen::Vector3d world = detail::times(body_to_world, accel);
  state_.inclination_error_rad =
      small_angle_atan2(std::sqrt(world.x() * world.x() + world.y() * world.y()), world.z());
  // Accelerations that come and go are filtered out by the low-pass. One that lasts through it
  // and changes the force's norm (a lift, a launch, a centrifuge) is rejected, for at most
  // accel_reject_max_s. The norm is the same in every frame, so no error of the estimate can
  // look like an acceleration here (a test of the force's direction against the estimated up
  // would see the estimate's own tilt, reject, let it grow and keep rejecting). A horizontal
  // acceleration leaves the norm almost as it is (4 m/s² adds 0.78): the low-pass alone answers
  // it, and the estimate returns to the accelerometer's up within a few τ_accel after it.
  const Eigen::Vector3d f = state_.accel_world.filter(world);
  if (coefficients_.accelerating(f)) {
    if (state_.accel_rejected_s < params_.accel_reject_max_s) {
      state_.accel_rejected_s += dt;
      state_.flags |= kStatusAccelRejected;
      return Eigen::Vector3d::Zero();
    }
  } else {
    state_.accel_rejected_s = 0;
  }
  // δ_a = θ û turns the filtered up f onto +z: û θ = (f_y, −f_x, 0) θ/ρ, ρ = |f_xy|, which is
  // horizontal, so the correction cannot touch heading. θ = atan2(ρ, f_z); below 1 mrad (once
  // converged, θ is the correction of one block, tens of micro-radians) the series
  // θ/ρ = (1/f_z)(1 − r/3 + r²/5), r = ρ²/f_z² = tan²θ, is exact to rounding (left out:
  // r³/7 < 2e-19) and saves the sqrt.
  const double rho2 = f.x() * f.x() + f.y() * f.y();
  double theta_over_rho;
  if (f.z() > 0 && rho2 < 1e-6 * f.z() * f.z()) [[likely]] {
    const double inv_fz = 1 / f.z();
    const double r = rho2 * (inv_fz * inv_fz);
    theta_over_rho = inv_fz * (1 + r * (-1.0 / 3 + r * (1.0 / 5)));
  } else if (rho2 > 0) {
    const double rho = std::sqrt(rho2);
    theta_over_rho = std::atan2(rho, f.z()) / rho;
  } else {
    return Eigen::Vector3d::Zero();  // exactly level (or exactly upside down: no axis to use)
  }
  state_.inclination_correction_rad = Eigen::Vector3d(f.y(), -f.x(), 0.0) * theta_over_rho;
  return state_.inclination_correction_rad;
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
  const double psi = small_angle_atan2(m.x(), m.y());
  auto& s = state_;
  s.heading_error_rad = psi;
  if (!s.mag_reference_valid) {
    s.mag_norm_reference = norm;
    s.mag_sin_dip_reference = sin_dip;
    s.mag_reference_valid = true;
    // The first heading (align_heading) comes from a single reading: the filter starts as if
    // from one second's worth of field (variance r), so that the heading is the mean of the
    // readings so far until it settles at r / τ_m.
    s.heading_variance_rad2 = coefficients_.heading_noise_density;
  }
  const double expected_psi = predict_heading(body_to_world, gyro_mean, dt);
  // A rejected block is corrected by what the scale error explains alone.
  if (!field_usable(norm, sin_dip, gyro_mean, dt, events)) return {0, 0, expected_psi};
  return {0, 0, update_heading(psi, expected_psi, dt)};
}

double DriftCorrection::predict_heading(const Eigen::Matrix3d& body_to_world,
                                        const Eigen::Vector3d& gyro_mean, double dt) {
  // A gyro reading (1 + ŝ) times the true rate has turned the estimate by ŝ θ too far about the
  // vertical over a block that turned it by θ, which moves the field's heading ψ by h ŝ, h = −θ
  // (ψ is measured from +y towards +x, against the turn): that is what ψ should show now, and
  // the correction turns it back whatever the field does. The heading's error e and ŝ evolve as
  // e ← e + h ŝ, ŝ ← ŝ: P ← F P Fᵀ + Q with F = [1 h; 0 1].
  auto& s = state_;
  const double h = -(body_to_world(2, 0) * gyro_mean.x() + body_to_world(2, 1) * gyro_mean.y() +
                     body_to_world(2, 2) * gyro_mean.z()) *
                   dt;  // rad: −θ, θ = (R ω)_z dt the angle turned about the vertical (eq. 2.4)
  const double expected_psi = h * s.heading_scale_error;
  s.heading_variance_rad2 += h * (2 * s.heading_scale_covariance + h * s.heading_scale_variance) +
                             coefficients_.heading_walk(dt);
  s.heading_scale_covariance += h * s.heading_scale_variance;
  return expected_psi;
}

bool DriftCorrection::field_usable(double norm, double sin_dip, const Eigen::Vector3d& gyro_mean,
                                   double dt, std::uint32_t& events) {
  auto& s = state_;
  const auto& c = coefficients_;
  // The tests see the norm and dip low-passed over tau_mag_test_s: the noise of single
  // readings (and the scatter a lagging magnetometer shows while turning fast) averages out, a
  // disturbance lasts.
  if (s.mag_test_started) {
    s.mag_norm_lowpass += c.mag_test_gain * (norm - s.mag_norm_lowpass);
    s.mag_sin_dip_lowpass += c.mag_test_gain * (sin_dip - s.mag_sin_dip_lowpass);
  } else {
    s.mag_norm_lowpass = norm;
    s.mag_sin_dip_lowpass = sin_dip;
    s.mag_test_started = true;
  }
  if (!agrees_with(s.mag_norm_reference, s.mag_sin_dip_reference, s.mag_norm_lowpass,
                   s.mag_sin_dip_lowpass)) {
    s.mag_undisturbed_s = 0;
    if (!field_moved_here(norm, sin_dip, gyro_mean, dt)) {
      s.mag_rejected_s += dt;
      s.flags |= kStatusMagRejected;
      return false;
    }
    s.mag_norm_reference = s.mag_candidate_norm;
    s.mag_sin_dip_reference = s.mag_candidate_sin_dip;
    s.mag_undisturbed_s = params_.mag_undisturbed_min_s;
    events |= kStatusMagReferenceReset;
  } else if (s.mag_rejected_s > 0 && s.mag_undisturbed_s < params_.mag_undisturbed_min_s) {
    // Within a disturbance, readings that pass by chance come in short runs: the field must
    // agree for mag_undisturbed_min_s before it is used again.
    s.mag_undisturbed_s += dt;
    s.mag_rejected_s += dt;
    s.flags |= kStatusMagRejected;
    return false;
  }
  s.mag_rejected_s = 0;
  s.mag_candidate_s = 0;
  const double k_ref = c.mag_reference_gain;
  s.mag_norm_reference += k_ref * (norm - s.mag_norm_reference);
  s.mag_sin_dip_reference += k_ref * (sin_dip - s.mag_sin_dip_reference);
  return true;
}

bool DriftCorrection::field_moved_here(double norm, double sin_dip,
                                       const Eigen::Vector3d& gyro_mean, double dt) {
  // A field that differs from the reference but agrees with itself while the sensor turns (so
  // that a magnet carried along, whose field's norm changes as the sensor turns, cannot pass)
  // is the field here now: the sensor has moved. Checked against a candidate learned like the
  // reference.
  auto& s = state_;
  const double k = coefficients_.mag_reference_gain;
  if (agrees_with(s.mag_candidate_norm, s.mag_candidate_sin_dip, s.mag_norm_lowpass,
                  s.mag_sin_dip_lowpass)) {
    if (gyro_mean.squaredNorm() > rest_gyro2_) s.mag_candidate_s += dt;
    s.mag_candidate_norm += k * (norm - s.mag_candidate_norm);
    s.mag_candidate_sin_dip += k * (sin_dip - s.mag_candidate_sin_dip);
  } else {
    s.mag_candidate_norm = norm;
    s.mag_candidate_sin_dip = sin_dip;
    s.mag_candidate_s = 0;
  }
  return s.mag_candidate_s >= params_.mag_reject_max_s;
}

double DriftCorrection::update_heading(double psi, double expected_psi, double dt) {
  // The field's disagreement beyond what the scale error explains updates both states.
  auto& s = state_;
  const double innovation = psi - expected_psi;
  const double k = coefficients_.heading_gain(s.heading_variance_rad2, dt);
  // (0 / 0 only with tau_mag_s = 0, a heading taken whole from every reading, not turning)
  const double k_scale =
      s.heading_variance_rad2 > 0 ? k * s.heading_scale_covariance / s.heading_variance_rad2 : 0.0;
  s.heading_scale_error = std::clamp(s.heading_scale_error + k_scale * innovation,
                                     -DriftCorrectionCoefficients::kMaxHeadingScaleError,
                                     DriftCorrectionCoefficients::kMaxHeadingScaleError);
  s.heading_scale_variance -= k_scale * s.heading_scale_covariance;
  s.heading_scale_covariance *= 1 - k;
  s.heading_variance_rad2 *= 1 - k;
  return expected_psi + k * innovation;
}

bool DriftCorrection::agrees_with(double norm_reference, double sin_dip_reference, double norm,
                                  double sin_dip) const {
  // The dip is compared through its sine: to first order a dip change Δ moves it by cos(dip) Δ.
  const double cos_dip_reference =
      std::sqrt(std::max(1 - sin_dip_reference * sin_dip_reference, 0.0));
  return std::abs(norm - norm_reference) <= params_.mag_norm_reject * norm_reference &&
         std::abs(sin_dip - sin_dip_reference) <= coefficients_.sin_dip_reject * cos_dip_reference;
}

bool DriftCorrection::bias_has_stepped() const {
  // A rate that is left after the bias is either a bias that changed or a slow real turn (a
  // rest detector cannot tell them apart below its threshold). The accelerometer can, for every
  // axis but the vertical: a real turn tilts gravity in the body frame as the gyro predicts, a
  // bias only tilts the prediction. The rate is a bias when the gyro's prediction has moved
  // clearly (kMinTurnRad: over ten times the direction noise of the 0.5 s low-passed reading of
  // an accelerometer with 0.02 m/s² of noise) and the measured up has not followed it halfway.
  constexpr double kMinTurnRad = 3e-3;
  const auto& s = state_;
  const Eigen::Vector3d up = s.accel_lowpass_m_s2.normalized();
  const double predicted = (s.rest_up_predicted - s.rest_up_measured).norm();
  return predicted > kMinTurnRad && (up - s.rest_up_measured).norm() < 0.5 * predicted;
}

void DriftCorrection::learn_bias(const Eigen::Matrix3d& body_to_world, const Eigen::Vector3d& delta,
                                 const CorrectionBlock& block, const Eigen::Vector3d& gyro_mean) {
  auto& s = state_;
  const double walk = params_.bias_random_walk_rad_s_sqrt_s;
  s.bias_variance += walk * walk * block.duration_s;
  Eigen::Vector3d bias_step = Eigen::Vector3d::Zero();  // rad/s, added to the learned offset
  if (s.at_rest) {
    // Kalman update with the block's mean rate as a measurement of the remaining bias (the
    // same as one update per sample: the mean of n rates has 1/n of a rate's variance). A
    // low-passed rate far beyond what the variance allows, which the accelerometer shows is no
    // real turn (bias_has_stepped), means the bias has changed (a step, a warm-up): the variance
    // is raised to what is seen, so it is learned within seconds.
    const double n = block.samples;
    const double seen = s.gyro_lowpass_rad_s.squaredNorm() / 3;
    const double mean_noise =
        s.gyro_noise_variance * (block.duration_s / n) / params_.tau_rest_filter_s;
    if (seen > 9 * (s.bias_variance + mean_noise) && bias_has_stepped()) {
      s.bias_variance = seen;
      s.rest_up_measured = s.accel_lowpass_m_s2.normalized();
      s.rest_up_predicted = s.rest_up_measured;
    }
    const double mean_variance = s.gyro_noise_variance / n;
    const double gain = s.bias_variance / (s.bias_variance + mean_variance);
    bias_step = gain * gyro_mean;
    s.bias_variance *= 1 - gain;
  } else if (params_.tau_motion_bias_s > 0 && !(s.flags & kStatusAccelRejected)) {
    // The correction's rate in the body frame is minus the bias it compensates.
    bias_step = -coefficients_.motion_bias_rate_hz * detail::transpose_times(body_to_world, delta);
  }
  s.bias_offset_rad_s = (s.bias_offset_rad_s + bias_step)
                            .cwiseMax(-params_.bias_limit_rad_s)
                            .cwiseMin(params_.bias_limit_rad_s);
  s.bias_variance =
      std::min(s.bias_variance, params_.bias_sigma_init_rad_s * params_.bias_sigma_init_rad_s);
}

std::uint32_t DriftCorrection::correct(Eigen::Quaterniond& q, const Eigen::Vector3d& bias_seed_raw,
                                       Eigen::Vector3d& bias_raw) {
  auto& s = state_;
  const CorrectionBlock& block = s.block;
  const double dt = block.duration_s;
  if (!DriftCorrectionCoefficients::interval_fits(dt, s.gains_interval_s)) [[unlikely]] {
    coefficients_.set_interval(params_, dt);
    s.accel_world.set_interval(dt, params_.tau_accel_s);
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
  detect_rest(block, gyro_mean, has_accel ? &accel_mean : nullptr);
  if (s.at_rest) s.flags |= kStatusAtRest;

  // One rotation matrix serves every rotation of the block (eq. 2.4 as R v). R⁻¹ δ below is the
  // same before and after the correction, which turns about δ itself.
  const Eigen::Matrix3d body_to_world = q.toRotationMatrix();
  Eigen::Vector3d delta = Eigen::Vector3d::Zero();  // world-frame rotation vector, rad
  if (has_accel) delta += accel_correction(body_to_world, accel_mean, dt);
  if (has_mag) delta += mag_correction(body_to_world, mag_mean, gyro_mean, dt, events);
  q = s3::compose(small_rotation(0.5 * delta), q);  // exp(δ/2) ⊗ q (eq. 2.7)
  // The filtered specific force turns with the world frame's correction (δ is tens of µrad:
  // to first order, v ← v + δ × v).
  if (s.accel_world.started) s.accel_world.rotate_small(delta);

  if (params_.estimate_bias) {
    learn_bias(body_to_world, delta, block, gyro_mean);
    // Uncalibrated and bias-only calibrated gyros (the usual case) skip the product.
    bias_raw = bias_seed_raw + (gyro_matrix_is_identity_
                                    ? s.bias_offset_rad_s
                                    : detail::times(gyro_matrix_inverse_, s.bias_offset_rad_s));
  }
  s.block.clear();
  return events;
}

}  // namespace imutrack
