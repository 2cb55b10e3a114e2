#include "imutrack/tracker/forward_backward_smoother.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "fixed_size_products.hpp"
#include "imutrack/tracker/correction_interval.hpp"
#include "imutrack/tracker/drift_correction.hpp"
#include "imutrack/tracker/plausible_reading.hpp"
#include "imutrack/tracker/s3.hpp"
#include "imutrack/tracker/vector_lowpass.hpp"
#include "lowpass_gain.hpp"

namespace imutrack {

namespace {

constexpr std::uint32_t kCorrectionFlags =
    kStatusAtRest | kStatusAccelRejected | kStatusMagRejected | kStatusMagReferenceReset;
// A flag of the smoother's own, cleared before an estimate is handed out: both passes rejected
// the field here (step 4 holds the heading).
constexpr std::uint32_t kMagRejectedByBoth = 1u << 31;
static_assert((kMagRejectedByBoth & (kStatusRejected | kCorrectionFlags)) == 0);

// The passes' longest correction period, s (pass_params).
constexpr double kPassCorrectionPeriodS = 0.02;

// What has_ holds per sample.
constexpr std::uint8_t kHasAccel = 1, kHasMag = 2, kForce = 4, kField = 8;

bool refused(std::uint32_t status) {
  return (status & kStatusRejected) != 0;
}

// Samples whose rate was integrated over the interval before them (the others start the stream,
// follow a gap or a resume, or were refused).
bool integrated(std::uint32_t status) {
  return !(status & (kStatusRejected | kStatusFirstSample | kStatusGap | kStatusResumed));
}

// A reading as floats: beyond a float's range, the sign at its limit (still beyond any IMU's,
// so refused as the live tracker refuses it); NaN and infinities as they are.
std::array<float, 3> to_float(const Eigen::Vector3d& v) {
  constexpr double kMax = std::numeric_limits<float>::max();
  std::array<float, 3> f;
  for (int i = 0; i < 3; ++i) {
    const double x = v[i];
    f[i] = static_cast<float>(std::isfinite(x) && std::abs(x) > kMax ? std::copysign(kMax, x) : x);
  }
  return f;
}

Eigen::Vector3d to_double(const std::array<float, 3>& f) {
  return {f[0], f[1], f[2]};
}

// The rotation that takes the unit vector e onto +z about a horizontal axis: axis
// (e_y, −e_x, 0)/ρ, angle θ with cos θ = e_z, so (cos θ/2, axis · sin θ/2) and, with
// ρ = sin θ = 2 sin θ/2 cos θ/2, the vector part is (e_y, −e_x, 0) / (2 cos θ/2).
Eigen::Quaterniond level_onto_z(const Eigen::Vector3d& e) {
  const double c = std::sqrt(std::max(0.5 * (1 + e.z()), 0.0));
  if (c < 1e-6) return Eigen::Quaterniond(0, 1, 0, 0);  // upside down: any horizontal axis
  return Eigen::Quaterniond(c, 0.5 * e.y() / c, -0.5 * e.x() / c, 0);
}

double wrap_angle(double a) {
  constexpr double pi = std::numbers::pi;
  return a > pi ? a - 2 * pi : a < -pi ? a + 2 * pi : a;
}

// The intervals between the samples that have `bit`, in order: dt of the first is from the
// log's first sample. forward(i, dt) and backward(i, dt) visit them; backwards, the step into a
// sample spans the interval of the one after it (and the last one's own).
template <typename Times, typename Has, typename Visit>
void forward_over(const Times& t, const Has& has, std::uint8_t bit, Visit&& visit) {
  double previous = t.empty() ? 0 : t.front();
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!(has[i] & bit)) continue;
    visit(i, t[i] - previous);
    previous = t[i];
  }
}

template <typename Times, typename Has, typename Visit>
void backward_over(const Times& t, const Has& has, std::uint8_t bit, Visit&& visit) {
  std::size_t i = t.size();
  while (i > 0 && !(has[i - 1] & bit)) --i;
  if (i == 0) return;
  std::size_t current = i - 1;
  // The last one steps over its own interval.
  std::size_t before = current;
  while (before > 0 && !(has[before - 1] & bit)) --before;
  double dt = t[current] - (before > 0 ? t[before - 1] : t.front());
  for (;;) {
    visit(current, dt);
    std::size_t previous = current;
    while (previous > 0 && !(has[previous - 1] & bit)) --previous;
    if (previous == 0) return;
    dt = t[current] - t[previous - 1];
    current = previous - 1;
  }
}

}  // namespace

void ForwardBackwardSmoother::add(const ImuSample& s) {
  t_s_.push_back(s.t_s);
  gyro_.push_back(to_float(s.gyro_rad_s));
  accel_.push_back(s.accel_m_s2 ? to_float(*s.accel_m_s2) : Float3{});
  mag_.push_back(s.mag_uT ? to_float(*s.mag_uT) : Float3{});
  has_.push_back(
      static_cast<std::uint8_t>((s.accel_m_s2 ? kHasAccel : 0) | (s.mag_uT ? kHasMag : 0)));
}

ImuSample ForwardBackwardSmoother::sample(std::size_t i) const {
  ImuSample s;
  s.t_s = t_s_[i];
  s.gyro_rad_s = to_double(gyro_[i]);
  if (has_[i] & kHasAccel) s.accel_m_s2 = to_double(accel_[i]);
  if (has_[i] & kHasMag) s.mag_uT = to_double(mag_[i]);
  return s;
}

// The passes' parameters: the live ones, but each field reading tested on its own (no low-pass
// before the test, no wait after a disturbance). A causal filter needs that hysteresis because it
// cannot see what comes next; here a reading is held only where both passes, one from each
// side, reject it. (With the live hysteresis, the readings a lagging magnetometer scatters while
// the sensor turns fast were used, and 9D offline lost 0.1–0.8° on four of the nine BROAD trials.)
TrackerParams ForwardBackwardSmoother::pass_params() const {
  TrackerParams p = params_;
  // What the smoother keeps of the passes, per sample, is their bias and flags, which change
  // once per correction: offline, with no per-sample budget, they change at least every 20 ms
  // (on BROAD 07, at the live 40 ms the offline total is 0.12° worse).
  p.drift.correction_period_s = std::min(p.drift.correction_period_s, kPassCorrectionPeriodS);
  p.drift.tau_mag_test_s = 0;
  p.drift.mag_undisturbed_min_s = 0;
  return p;
}

// The live tracker forward, its bias, σ and flags kept per sample (or, in gyro mode, its
// estimates handed out).
void ForwardBackwardSmoother::forward_pass(const std::function<void(const Estimate&)>* emit) {
  Tracker forward(emit ? params_ : pass_params());
  bool first = true;
  for (std::size_t i = 0; i < size(); ++i) {
    const Estimate& e = forward.update(sample(i));
    if (emit) {
      (*emit)(e);
      continue;
    }
    bias_[i] = to_float(e.bias_rad_s);
    sigma_[i] = static_cast<float>(e.bias_sigma_rad_s);
    status_[i] = e.status;
    if (first && !refused(e.status)) {
      first_q_ = e.q;
      first = false;
    }
  }
  counters_ = forward.counters();
  mode_ = forward.mode();
  final_bias_ = forward.gyro_bias_rad_s();
  backward_seed_bias_ = forward.gyro_bias_rad_s();
  backward_start_ = forward.estimate().q;
}

// Step 1. Time t → −t, so it still increases, and body rates negated; the bias of the negated
// rates is the negated bias (ω = T (−raw − (−b)) = −T (raw − b)). Sample k's rate is held over
// (t_{k−1}, t_k], so the backward step from t_{k+1} to t_k takes sample k+1's rate. Each sample's
// flags and bias are fused with the forward pass's as the backward pass reaches it: a rest is
// one where either pass found it; the biases by inverse variance,
// b = (b_f/σ_f² + b_b/σ_b²) / (1/σ_f² + 1/σ_b²).
void ForwardBackwardSmoother::backward_pass() {
  TrackerParams reverse = pass_params();
  reverse.mode = mode_;
  reverse.initial_orientation = backward_start_;
  reverse.gyro_bias_rad_s = -backward_seed_bias_;
  Tracker backward(reverse);
  for (std::size_t i = size(); i-- > 0;) {
    ImuSample s = sample(i);
    s.t_s = -s.t_s;
    s.gyro_rad_s = -to_double(gyro_[i + 1 < size() ? i + 1 : i]);
    const Estimate& b = backward.update(s);
    std::uint32_t& status = status_[i];
    const bool both_rejected = (status & b.status & kStatusMagRejected) != 0;
    if (!refused(status)) {
      status = (status & ~kCorrectionFlags) | ((status | b.status) & kStatusAtRest);
    }
    if (both_rejected) status |= kMagRejectedByBoth;
    const double sigma_f = sigma_[i], sigma_b = b.bias_sigma_rad_s;
    if (sigma_f > 0 && sigma_b > 0) {  // without bias learning both passes keep the seed
      const double wf = 1 / (sigma_f * sigma_f), wb = 1 / (sigma_b * sigma_b);
      bias_[i] = to_float((wf * to_double(bias_[i]) - wb * b.bias_rad_s) / (wf + wb));
      sigma_[i] = static_cast<float>(1 / std::sqrt(wf + wb));
    }
  }
}

// Step 2: the gyro alone, with the fused bias, from the forward pass's first orientation.
// visit(i, q, omega) for every sample not refused.
template <typename Visit>
void ForwardBackwardSmoother::integrate_gyro(Visit&& visit) const {
  GyroIntegrator integrator(params_.integrator, first_q_);
  const bool scaled = params_.gyro_matrix != Eigen::Matrix3d::Identity();
  double previous_t = 0;
  for (std::size_t i = 0; i < size(); ++i) {
    if (refused(status_[i])) continue;
    const Eigen::Vector3d raw = to_double(gyro_[i]) - to_double(bias_[i]);
    const Eigen::Vector3d omega = scaled ? detail::times(params_.gyro_matrix, raw) : raw;
    if (integrated(status_[i])) {
      integrator.step(omega, t_s_[i] - previous_t);
    } else {
      integrator.forget_previous_interval();
    }
    previous_t = t_s_[i];
    visit(i, integrator.orientation(), omega);
  }
}

// Step 3, first half: the specific force in the gyro's frame, low-passed forward and then
// backward (the live filter's Butterworth over τ_accel, made anew when the interval changes by
// more than its tolerance).
void ForwardBackwardSmoother::filter_force() {
  integrate_gyro([&](std::size_t i, const Eigen::Quaterniond& q, const Eigen::Vector3d&) {
    if (!(has_[i] & kHasAccel)) return;
    const Eigen::Vector3d body =
        detail::times(params_.accel_matrix, to_double(accel_[i]) - params_.accel_bias);
    if (!within_range(body, params_.max_specific_force_m_s2)) return;  // as the live filter
    force_[i] = to_float(detail::times(q.toRotationMatrix(), body));
    has_[i] |= kForce;
  });
  for (const bool reverse : {false, true}) {
    VectorLowpass filter;
    double coefficients_dt = 0;
    const auto step = [&](std::size_t i, double dt) {
      if (dt > 0 &&
          std::abs(dt - coefficients_dt) > kCorrectionIntervalTolerance * coefficients_dt) {
        filter.set_interval(dt, params_.drift.tau_accel_s);
        coefficients_dt = dt;
      }
      if (coefficients_dt > 0) force_[i] = to_float(filter.filter(to_double(force_[i])));
    };
    if (reverse) {
      backward_over(t_s_, has_, kForce, step);
    } else {
      forward_over(t_s_, has_, kForce, step);
    }
  }
}

// Step 3, second half: a running levelling rotation L turns the filtered force up, each usable
// sample L ← level(L f) ⊗ L (held while the force's norm says the sensor accelerates, for at most
// accel_reject_max_s); visit(i, L ⊗ q, omega) for every sample not refused. Deterministic: each
// call gives the same orientations.
template <typename Visit>
void ForwardBackwardSmoother::level(Visit&& visit) {
  const DriftCorrectionParams& p = params_.drift;
  const ForceNormTest limits(p);  // the live filter's test of the force's norm
  Eigen::Quaterniond leveling = Eigen::Quaterniond::Identity();
  double rejected_s = 0, previous_force_t = t_s_.empty() ? 0 : t_s_.front();
  integrate_gyro([&](std::size_t i, const Eigen::Quaterniond& q, const Eigen::Vector3d& omega) {
    if (has_[i] & kForce) {
      const double dt = t_s_[i] - previous_force_t;
      previous_force_t = t_s_[i];
      const Eigen::Vector3d f = to_double(force_[i]);
      const bool accelerating = limits.accelerating(f);
      if (accelerating && rejected_s < p.accel_reject_max_s) {
        rejected_s += dt;
        status_[i] |= kStatusAccelRejected;
      } else {
        if (!accelerating) rejected_s = 0;
        if (f.squaredNorm() > 0) {
          leveling = s3::compose(level_onto_z(s3::rotate(leveling, f).normalized()), leveling);
          leveling.normalize();
        }
      }
    }
    visit(i, s3::compose(leveling, q), omega);
  });
}

// Step 4 (9D), after a levelling pass has written psi_: ψ filtered forwards then backwards over
// τ_mag; held (gain 0) where both passes rejected the field.
void ForwardBackwardSmoother::filter_heading() {
  const DriftCorrectionParams& p = params_.drift;
  for (const bool reverse : {false, true}) {
    bool started = false;
    double d = 0;
    const auto step = [&](std::size_t i, double dt) {
      if (!started) {
        d = psi_[i];
        started = true;
      }
      if (status_[i] & kMagRejectedByBoth) {
        status_[i] |= kStatusMagRejected;
      } else {
        d = wrap_angle(d + detail::lowpass_gain(dt, p.tau_mag_s) * wrap_angle(psi_[i] - d));
      }
      psi_[i] = static_cast<float>(d);
    };
    if (reverse) {
      backward_over(t_s_, has_, kField, step);
    } else {
      forward_over(t_s_, has_, kField, step);
    }
  }
}

void ForwardBackwardSmoother::run(const std::function<void(const Estimate&)>& emit) {
  if (size() == 0) return;
  bias_.resize(size());
  sigma_.resize(size());
  status_.resize(size());
  forward_pass(nullptr);
  if (mode_ != TrackingMode::six_d && mode_ != TrackingMode::nine_d) {
    // Gyro mode needs no smoothing: the forward pass, run again, is the answer.
    forward_pass(&emit);
    return;
  }
  backward_pass();
  force_.resize(size());
  filter_force();
  const bool nine_d = mode_ == TrackingMode::nine_d;
  if (nine_d) {
    psi_.resize(size());
    level([&](std::size_t i, const Eigen::Quaterniond& q, const Eigen::Vector3d&) {
      if (!(has_[i] & kHasMag)) return;
      const Eigen::Vector3d m =
          detail::times(params_.mag_matrix, to_double(mag_[i]) - params_.mag_bias);
      if (!within_range(m, params_.max_field_uT)) return;  // as the live filter
      const Eigen::Vector3d world = s3::rotate(q, m);
      if (!(world.x() * world.x() + world.y() * world.y() > 0)) return;
      psi_[i] = static_cast<float>(std::atan2(world.x(), world.y()));
      has_[i] |= kField;
    });
    filter_heading();
  }
  // The last pass: levelled again (the same rotations), turned by the heading correction (held
  // between readings), and handed out. status_ already has the levelling pass's flags, which the
  // repeat sets again.
  Estimate e;
  double heading = 0;
  bool heading_known = false;
  std::size_t next = 0;
  const auto emit_refused_until = [&](std::size_t end) {
    for (; next < end; ++next) {
      Estimate r = e;
      r.t_s = t_s_[next];
      r.status = status_[next] & ~kMagRejectedByBoth;
      r.sequence = next;
      emit(r);
    }
  };
  // ψ of the first reading holds until then (as in the forward filter's start).
  for (std::size_t i = 0; nine_d && i < size() && !heading_known; ++i) {
    if (has_[i] & kField) {
      heading = psi_[i];
      heading_known = true;
    }
  }
  level([&](std::size_t i, const Eigen::Quaterniond& q, const Eigen::Vector3d& omega) {
    emit_refused_until(i);
    if (nine_d && (has_[i] & kField)) heading = psi_[i];
    e.t_s = t_s_[i];
    e.q = nine_d ? s3::compose(s3::exp_half<double>(Eigen::Vector3d(0, 0, 0.5 * heading)), q) : q;
    e.omega_rad_s = omega;
    e.bias_rad_s = to_double(bias_[i]);
    e.bias_sigma_rad_s = sigma_[i];
    e.inclination_error_deg = 0;
    e.heading_error_deg = 0;
    e.gyro_scale_error = 0;
    e.status = status_[i] & ~kMagRejectedByBoth;
    e.sequence = i;
    emit(e);
    next = i + 1;
  });
  emit_refused_until(size());
}

SmoothedRun smooth_forward_backward(const std::vector<ImuSample>& samples,
                                    const TrackerParams& params) {
  ForwardBackwardSmoother smoother(params);
  for (const ImuSample& s : samples) smoother.add(s);
  SmoothedRun run;
  run.estimates.reserve(samples.size());
  smoother.run([&](const Estimate& e) { run.estimates.push_back(e); });
  run.counters = smoother.counters();
  run.mode = smoother.mode();
  run.final_bias = smoother.final_bias();
  return run;
}

}  // namespace imutrack
