#include "smoothing_stages.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "fixed_size_products.hpp"
#include "imutrack/tracker/correction_interval.hpp"
#include "imutrack/tracker/plausible_reading.hpp"
#include "imutrack/tracker/s3.hpp"
#include "lowpass_gain.hpp"
#include "smoother_samples.hpp"

namespace imutrack::detail {

namespace {

// How long a window grows, in lags, before its backward filter runs over it and hands on all but
// the last lag. A window of N lags filters each sample backwards N/(N − 1) times on average: the
// force's lag is short (30 s by default), so its window can be 4 lags (4/3 times); the heading's
// (200 s) holds most of the smoother's memory, so it is 2 lags (each sample twice).
constexpr double kForceWindowLags = 4, kHeadingWindowLags = 2;

// The rotation that takes u, of norm n, onto +z about a horizontal axis: with e = u/n, the axis
// is (e_y, −e_x, 0)/ρ and the angle θ has cos θ = e_z, so the rotation is (cos θ/2, axis ·
// sin θ/2); with ρ = sin θ = 2 sin θ/2 cos θ/2 that is (cos θ/2, (e_y, −e_x, 0) / (2 cos θ/2)),
// which is (n + u_z, u_y, −u_x, 0) / √(2n(n + u_z)). n comes from the force itself (a rotation
// keeps it), so that the running levelling waits on one square root a step, not three.
Eigen::Quaterniond level_onto_z(const Eigen::Vector3d& u, double n) {
  const double c = n + u.z();
  if (c < 2e-12 * n) return Eigen::Quaterniond(0, 1, 0, 0);  // upside down: any horizontal axis
  const double scale = 1 / std::sqrt(2 * n * c);
  return Eigen::Quaterniond(c * scale, u.y() * scale, -u.x() * scale, 0);
}

double wrap_angle(double a) {
  constexpr double pi = std::numbers::pi;
  return a > pi ? a - 2 * pi : a < -pi ? a + 2 * pi : a;
}

// One step of the Butterworth over τ_accel, its coefficients made anew when the interval
// changes by more than their tolerance (as the live filter's); before any interval, the input.
std::array<float, 3> force_step(VectorLowpass& filter, double& filter_dt_s, double dt_s,
                                double tau_s, const std::array<float, 3>& force) {
  if (dt_s > 0 && std::abs(dt_s - filter_dt_s) > kCorrectionIntervalTolerance * filter_dt_s) {
    filter.set_interval(dt_s, tau_s);
    filter_dt_s = dt_s;
  }
  return filter_dt_s > 0 ? to_float(filter.filter(to_double(force))) : force;
}

// One step of the heading disagreement's low-pass over τ_mag, either way: it starts at the first
// reading, and holds where both passes rejected the field (flagged so).
void heading_step(double& d, bool& started, float psi, double dt_s, double tau_s,
                  std::uint32_t& status) {
  if (!started) {
    d = psi;
    started = true;
  }
  if (status & kMagRejectedByBoth) {
    status |= kStatusMagRejected;
  } else {
    d = wrap_angle(d + lowpass_gain(dt_s, tau_s) * wrap_angle(psi - d));
  }
}

// Visits the window's samples that have `bit` from the last to the first, as a filter run
// backwards in time steps: the step into a sample spans the interval after it, the last one's
// its own (from the one before it, or from before_t_s when the window has no earlier one).
template <typename Item, typename Visit>
void backward_over(LagWindow<Item>& window, std::uint8_t bit, double before_t_s, Visit&& visit) {
  std::size_t k = window.size();
  while (k > 0 && !(window[k - 1].has & bit)) --k;
  if (k == 0) return;
  std::size_t current = k - 1;
  std::size_t before = current;
  while (before > 0 && !(window[before - 1].has & bit)) --before;
  double dt = window[current].t_s - (before > 0 ? window[before - 1].t_s : before_t_s);
  for (;;) {
    visit(window[current], dt);
    std::size_t previous = current;
    while (previous > 0 && !(window[previous - 1].has & bit)) --previous;
    if (previous == 0) return;
    dt = window[current].t_s - window[previous - 1].t_s;
    current = previous - 1;
  }
}

}  // namespace

SmoothingStages::SmoothingStages(const TrackerParams& params, bool nine_d, double first_t_s,
                                 const Eigen::Quaterniond& first_q, const SmoothingLag& lag,
                                 const std::function<void(const Estimate&)>& emit)
    : params_(params),
      nine_d_(nine_d),
      force_lag_s_(lag.time_constants * params.drift.tau_accel_s),
      heading_lag_s_(lag.time_constants * params.drift.tau_mag_s),
      max_window_samples_(std::max<std::size_t>(lag.max_window_samples, 2)),
      emit_(emit),
      limits_(params.drift),
      scaled_gyro_(params.gyro_matrix != Eigen::Matrix3d::Identity()),
      integrator_(params.integrator, first_q),
      clock_s_(-std::numeric_limits<double>::infinity()),
      previous_force_t_s_(first_t_s),
      last_final_force_t_s_(first_t_s),
      previous_level_t_s_(first_t_s),
      previous_field_t_s_(first_t_s),
      last_final_field_t_s_(first_t_s) {}

void SmoothingStages::push(const SpooledSample& sample) {
  into_gyro_frame(sample);
  if (gyro_frame_.back().clock_s - gyro_frame_[0].clock_s >= kForceWindowLags * force_lag_s_ ||
      gyro_frame_.size() >= max_window_samples_) {
    force_backward(false);
  }
}

void SmoothingStages::finish() {
  force_backward(true);
  heading_backward(true);
}

// How many samples from the window's front are final: those with lag_s of samples after them
// (at least half the window once it is full), or all of them.
template <typename Item>
std::size_t SmoothingStages::final_count(LagWindow<Item>& window, double lag_s, bool all) const {
  if (all || window.empty()) return window.size();
  const double until_s = window.back().clock_s - lag_s;
  std::size_t n = 0;
  while (n < window.size() && window[n].clock_s <= until_s) ++n;
  if (window.size() >= max_window_samples_) n = std::max(n, window.size() / 2);
  return n;
}

// Step 2: the gyro alone, with the fused bias, from the forward pass's first orientation; and
// step 3's specific force in that frame, low-passed forward.
void SmoothingStages::into_gyro_frame(const SpooledSample& sample) {
  GyroFrameSample& s = gyro_frame_.push_back();
  s.t_s = sample.t_s;
  if (std::isfinite(sample.t_s)) clock_s_ = std::max(clock_s_, sample.t_s);
  s.clock_s = clock_s_;
  s.bias_rad_s = sample.bias_rad_s;
  s.bias_sigma_rad_s = sample.bias_sigma_rad_s;
  s.status = sample.status;
  s.has = sample.has;
  s.mag_uT = sample.mag_uT;
  s.q = integrator_.orientation();
  s.omega_rad_s.setZero();
  if (refused(sample.status)) return;
  const Eigen::Vector3d raw = to_double(sample.gyro_rad_s) - to_double(sample.bias_rad_s);
  s.omega_rad_s = scaled_gyro_ ? Eigen::Vector3d(times(params_.gyro_matrix, raw)) : raw;
  if (integrated(sample.status)) {
    integrator_.step(s.omega_rad_s, sample.t_s - previous_t_s_);
  } else {
    integrator_.forget_previous_interval();
  }
  previous_t_s_ = sample.t_s;
  s.q = integrator_.orientation();
  if (!(sample.has & kHasAccel)) return;
  const Eigen::Vector3d body =
      times(params_.accel_matrix, to_double(sample.accel_m_s2) - params_.accel_bias);
  if (!within_range(body, params_.max_specific_force_m_s2)) return;  // as the live filter
  s.has |= kForce;
  const double dt = sample.t_s - previous_force_t_s_;
  previous_force_t_s_ = sample.t_s;
  s.forward_force = force_step(force_filter_, force_filter_dt_s_, dt, params_.drift.tau_accel_s,
                               to_float(s3::rotate(s.q, body)));
}

// Step 3's backward filter over the window, from its last force: the samples that are final
// have the zero-phase force, and go on to be levelled.
void SmoothingStages::force_backward(bool all) {
  const std::size_t n = final_count(gyro_frame_, force_lag_s_, all);
  if (n == 0) return;
  VectorLowpass filter;
  double filter_dt_s = 0;
  backward_over(gyro_frame_, kForce, last_final_force_t_s_, [&](GyroFrameSample& s, double dt) {
    s.force = force_step(filter, filter_dt_s, dt, params_.drift.tau_accel_s, s.forward_force);
  });
  for (std::size_t k = 0; k < n; ++k) {
    GyroFrameSample& s = gyro_frame_[k];
    if (s.has & kForce) last_final_force_t_s_ = s.t_s;
    level(s);
  }
  gyro_frame_.pop_front(n);
}

// Step 3's levelling: a running rotation L turns the filtered force up, each usable sample
// L ← level(L f) ⊗ L (held while the force's norm says the sensor accelerates, for at most
// accel_reject_max_s); then, in 9D, step 4's heading disagreement ψ, low-passed forward over
// τ_mag and held where both passes rejected the field.
void SmoothingStages::level(GyroFrameSample& s) {
  const DriftCorrectionParams& p = params_.drift;
  if (!refused(s.status)) {
    if (s.has & kForce) {
      const double dt = s.t_s - previous_level_t_s_;
      previous_level_t_s_ = s.t_s;
      const Eigen::Vector3d f = to_double(s.force);
      const bool accelerating = limits_.accelerating(f);
      if (accelerating && rejected_s_ < p.accel_reject_max_s) {
        rejected_s_ += dt;
        s.status |= kStatusAccelRejected;
      } else {
        if (!accelerating) rejected_s_ = 0;
        const double n = f.norm();
        if (n > 0) {
          leveling_ = s3::compose(level_onto_z(s3::rotate(leveling_, f), n), leveling_);
          // A product of unit quaternions: |L| drifts by rounding alone (gyro_integrator.hpp).
          if (++leveling_steps_ % GyroIntegrator::kNormCheckInterval == 0) {
            s3::renormalize_if_drifted(leveling_, GyroIntegrator::kCheckedTolerance);
          }
        }
      }
    }
    s.q = s3::compose(leveling_, s.q);
  }
  if (!nine_d_) {
    hand_out(s, 0);
    return;
  }
  LevelledSample& out = levelled_.push_back();
  static_cast<StagedSample&>(out) = s;
  out.forward_psi = out.psi = 0;
  if (!refused(out.status) && (out.has & kHasMag)) {
    const Eigen::Vector3d m = times(params_.mag_matrix, to_double(s.mag_uT) - params_.mag_bias);
    const Eigen::Vector3d world = s3::rotate(out.q, m);
    if (within_range(m, params_.max_field_uT) &&  // as the live filter
        world.x() * world.x() + world.y() * world.y() > 0) {
      out.has |= kField;
      const float psi = static_cast<float>(std::atan2(world.x(), world.y()));
      const double dt = out.t_s - previous_field_t_s_;
      previous_field_t_s_ = out.t_s;
      heading_step(heading_rad_, heading_started_, psi, dt, p.tau_mag_s, out.status);
      out.forward_psi = static_cast<float>(heading_rad_);
    }
  }
  if (levelled_.back().clock_s - levelled_[0].clock_s >= kHeadingWindowLags * heading_lag_s_ ||
      levelled_.size() >= max_window_samples_) {
    heading_backward(false);
  }
}

// Step 4's backward filter over the window, from its last field reading; the samples that are
// final are handed out.
void SmoothingStages::heading_backward(bool all) {
  const std::size_t n = final_count(levelled_, heading_lag_s_, all);
  if (n == 0) return;
  bool started = false;
  double d = 0;
  backward_over(levelled_, kField, last_final_field_t_s_, [&](LevelledSample& s, double dt) {
    heading_step(d, started, s.forward_psi, dt, params_.drift.tau_mag_s, s.status);
    s.psi = static_cast<float>(d);
  });
  // ψ of the first field reading holds until then (as in the forward filter's start).
  for (std::size_t k = 0; !heading_known_ && k < levelled_.size(); ++k) {
    if (levelled_[k].has & kField) {
      held_heading_rad_ = levelled_[k].psi;
      heading_known_ = true;
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    const LevelledSample& s = levelled_[k];
    if (s.has & kField) last_final_field_t_s_ = s.t_s;
    hand_out(s, s.psi);
  }
  levelled_.pop_front(n);
}

// The estimate: levelled, turned by the heading correction psi (held between readings). A refused
// sample gets its flags and the estimate before it.
void SmoothingStages::hand_out(const StagedSample& s, float psi) {
  const std::uint32_t status = s.status & ~kMagRejectedByBoth;
  if (refused(s.status)) {
    Estimate r = estimate_;
    r.t_s = s.t_s;
    r.status = status;
    r.sequence = sequence_++;
    emit_(r);
    return;
  }
  if (nine_d_ && (s.has & kField)) held_heading_rad_ = psi;
  Estimate& e = estimate_;
  e.t_s = s.t_s;
  e.q = nine_d_
            ? s3::compose(s3::exp_half<double>(Eigen::Vector3d(0, 0, 0.5 * held_heading_rad_)), s.q)
            : s.q;
  e.omega_rad_s = s.omega_rad_s;
  e.bias_rad_s = to_double(s.bias_rad_s);
  e.bias_sigma_rad_s = s.bias_sigma_rad_s;
  e.inclination_error_deg = 0;
  e.heading_error_deg = 0;
  e.gyro_scale_error = 0;
  e.status = status;
  e.sequence = sequence_++;
  emit_(e);
}

}  // namespace imutrack::detail
