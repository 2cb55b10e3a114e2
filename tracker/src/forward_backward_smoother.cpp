#include "imutrack/tracker/forward_backward_smoother.hpp"

#include <cmath>
#include <numbers>

#include "fixed_size_products.hpp"
#include "imutrack/tracker/drift_correction.hpp"
#include "imutrack/tracker/plausible_reading.hpp"
#include "imutrack/tracker/s3.hpp"
#include "imutrack/tracker/vector_lowpass.hpp"
#include "lowpass_gain.hpp"

namespace imutrack {

namespace {

constexpr std::uint32_t kCorrectionFlags =
    kStatusAtRest | kStatusAccelRejected | kStatusMagRejected | kStatusMagReferenceReset;

// Samples whose rate was integrated over the interval before them (the others start the stream,
// follow a gap or a resume, or were refused).
bool integrated(const Estimate& e) {
  return !(e.status & (kStatusRejected | kStatusFirstSample | kStatusGap | kStatusResumed));
}

bool refused(const Estimate& e) {
  return (e.status & kStatusRejected) != 0;
}

// What the backward pass leaves for the fusion: its bias (in the forward pass's raw units), its
// uncertainty and its flags; then whether both passes rejected the field here.
struct BackwardRecord {
  Eigen::Vector3d bias_rad_s = Eigen::Vector3d::Zero();
  double bias_sigma_rad_s = 0;
  std::uint32_t status = 0;
  bool mag_rejected_by_both = false;
};

// Step 1, the backward pass. Time t → −t, so it still increases, and body rates negated; the bias
// of the negated rates is the negated bias (ω = T (−raw − (−b)) = −T (raw − b)). Sample k's rate
// is held over (t_{k−1}, t_k], so the backward step from t_{k+1} to t_k takes sample k+1's rate.
std::vector<BackwardRecord> run_backward(const std::vector<ImuSample>& samples,
                                         const TrackerParams& params, const Tracker& forward) {
  TrackerParams reverse = params;
  reverse.mode = forward.mode();
  reverse.initial_orientation = forward.estimate().q;
  reverse.gyro_bias_rad_s = -forward.params().gyro_bias_rad_s;
  Tracker backward(reverse);
  std::vector<BackwardRecord> records(samples.size());
  for (std::size_t i = samples.size(); i-- > 0;) {
    ImuSample s = samples[i];
    s.t_s = -s.t_s;
    s.gyro_rad_s = -samples[i + 1 < samples.size() ? i + 1 : i].gyro_rad_s;
    const Estimate& b = backward.update(s);
    records[i] = {-b.bias_rad_s, b.bias_sigma_rad_s, b.status};
  }
  return records;
}

// The two passes' flags, before steps 3 and 4 set the smoother's own: a rest is one where either
// pass found it; where both rejected the field, step 4 holds the heading.
void combine_flags(std::vector<Estimate>& estimates, std::vector<BackwardRecord>& backward) {
  for (std::size_t i = 0; i < estimates.size(); ++i) {
    Estimate& f = estimates[i];
    BackwardRecord& b = backward[i];
    b.mag_rejected_by_both = (f.status & b.status & kStatusMagRejected) != 0;
    const std::uint32_t rest = (f.status | b.status) & kStatusAtRest;
    if (!refused(f)) f.status = (f.status & ~kCorrectionFlags) | rest;
  }
}

// Step 1, the fusion by inverse variance. Without bias learning both passes keep the seed.
void fuse_biases(std::vector<Estimate>& estimates, const std::vector<BackwardRecord>& backward) {
  for (std::size_t i = 0; i < estimates.size(); ++i) {
    Estimate& f = estimates[i];
    const BackwardRecord& b = backward[i];
    if (!(f.bias_sigma_rad_s > 0) || !(b.bias_sigma_rad_s > 0)) continue;
    const double wf = 1 / (f.bias_sigma_rad_s * f.bias_sigma_rad_s);
    const double wb = 1 / (b.bias_sigma_rad_s * b.bias_sigma_rad_s);
    f.bias_rad_s = (wf * f.bias_rad_s + wb * b.bias_rad_s) / (wf + wb);
    f.bias_sigma_rad_s = 1 / std::sqrt(wf + wb);
  }
}

// Step 2: the gyro alone, with the fused bias. Writes q and omega_rad_s of every estimate that was
// not refused.
void integrate_gyro(const std::vector<ImuSample>& samples, const TrackerParams& params,
                    std::vector<Estimate>& estimates) {
  std::size_t first = 0;
  while (first < estimates.size() && refused(estimates[first])) ++first;
  if (first == estimates.size()) return;
  GyroIntegrator integrator(params.integrator, estimates[first].q);
  const bool scaled = params.gyro_matrix != Eigen::Matrix3d::Identity();
  double previous_t = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    Estimate& e = estimates[i];
    if (refused(e)) continue;
    const Eigen::Vector3d raw = samples[i].gyro_rad_s - e.bias_rad_s;
    e.omega_rad_s = scaled ? detail::times(params.gyro_matrix, raw) : raw;
    if (integrated(e)) {
      integrator.step(e.omega_rad_s, samples[i].t_s - previous_t);
    } else {
      integrator.forget_previous_interval();
    }
    previous_t = samples[i].t_s;
    e.q = integrator.orientation();
  }
}

// One pass of the Butterworth filter over `values` (in place), forwards or backwards, at each
// sample's own interval (the coefficients are made anew when it changes by more than the live
// filter's tolerance, 1%).
void lowpass_in_place(std::vector<Eigen::Vector3d>& values, const std::vector<double>& dt_s,
                      double tau_s, bool backward) {
  VectorLowpass filter;
  double coefficients_dt = 0;
  const std::size_t n = values.size();
  for (std::size_t j = 0; j < n; ++j) {
    const std::size_t i = backward ? n - 1 - j : j;
    // Backwards, the step into sample i spans sample i+1's interval.
    const double dt = backward ? dt_s[i + 1 < n ? i + 1 : i] : dt_s[i];
    if (dt > 0 && std::abs(dt - coefficients_dt) >
                      DriftCorrectionCoefficients::kIntervalTolerance * coefficients_dt) {
      filter.set_interval(dt, tau_s);
      coefficients_dt = dt;
    }
    if (coefficients_dt > 0) values[i] = filter.filter(values[i]);
  }
}

// The rotation that takes the unit vector e onto +z about a horizontal axis: axis
// (e_y, −e_x, 0)/ρ, angle θ with cos θ = e_z, so (cos θ/2, axis · sin θ/2) and, with
// ρ = sin θ = 2 sin θ/2 cos θ/2, the vector part is (e_y, −e_x, 0) / (2 cos θ/2).
Eigen::Quaterniond level(const Eigen::Vector3d& e) {
  const double c = std::sqrt(std::max(0.5 * (1 + e.z()), 0.0));
  if (c < 1e-6) return Eigen::Quaterniond(0, 1, 0, 0);  // upside down: any horizontal axis
  return Eigen::Quaterniond(c, 0.5 * e.y() / c, -0.5 * e.x() / c, 0);
}

// Step 3. The specific force in the gyro's frame, filtered both ways, is turned up by a running
// levelling rotation L: each sample, L ← level(L f) ⊗ L, and the estimate becomes L ⊗ q.
void correct_inclination(const std::vector<ImuSample>& samples, const TrackerParams& params,
                         std::vector<Estimate>& estimates) {
  std::vector<std::size_t> index;  // samples with a usable reading
  std::vector<Eigen::Vector3d> force;
  std::vector<double> dt;
  double previous_t = samples.front().t_s;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const auto& a = samples[i].accel_m_s2;
    if (refused(estimates[i]) || !a) continue;
    const Eigen::Vector3d body = detail::times(params.accel_matrix, *a - params.accel_bias);
    if (!within_range(body, params.max_specific_force_m_s2)) continue;  // as the live filter
    index.push_back(i);
    force.push_back(detail::times(estimates[i].q.toRotationMatrix(), body));
    dt.push_back(samples[i].t_s - previous_t);
    previous_t = samples[i].t_s;
  }
  if (index.empty()) return;
  lowpass_in_place(force, dt, params.drift.tau_accel_s, false);
  lowpass_in_place(force, dt, params.drift.tau_accel_s, true);

  const DriftCorrectionParams& p = params.drift;
  const DriftCorrectionCoefficients limits(p);  // the live filter's test of the force's norm
  Eigen::Quaterniond leveling = Eigen::Quaterniond::Identity();
  double rejected_s = 0;
  std::size_t next = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    Estimate& e = estimates[i];
    if (refused(e)) continue;
    if (next < index.size() && index[next] == i) {
      const Eigen::Vector3d& f = force[next];
      const bool accelerating = limits.accelerating(f);
      if (accelerating && rejected_s < p.accel_reject_max_s) {
        rejected_s += dt[next];
        e.status |= kStatusAccelRejected;
      } else {
        if (!accelerating) rejected_s = 0;
        if (f.squaredNorm() > 0) {
          leveling = s3::compose(level(s3::rotate(leveling, f).normalized()), leveling);
          leveling.normalize();
        }
      }
      ++next;
    }
    e.q = s3::compose(leveling, e.q);
  }
}

double wrap_angle(double a) {
  constexpr double pi = std::numbers::pi;
  return a > pi ? a - 2 * pi : a < -pi ? a + 2 * pi : a;
}

// Step 4 (9D). ψ of each field reading, filtered forwards then backwards over τ_mag; held (gain 0)
// where both passes rejected the field, for at most mag_reject_max_s at a time.
void correct_heading(const std::vector<ImuSample>& samples, const TrackerParams& params,
                     const std::vector<BackwardRecord>& backward,
                     std::vector<Estimate>& estimates) {
  std::vector<std::size_t> index;
  std::vector<double> psi, dt;
  std::vector<bool> disturbed;
  double previous_t = samples.front().t_s;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const auto& raw = samples[i].mag_uT;
    if (refused(estimates[i]) || !raw) continue;
    const Eigen::Vector3d m = detail::times(params.mag_matrix, *raw - params.mag_bias);
    if (!within_range(m, params.max_field_uT)) continue;  // as the live filter
    const Eigen::Vector3d world = s3::rotate(estimates[i].q, m);
    if (!(world.x() * world.x() + world.y() * world.y() > 0)) continue;
    index.push_back(i);
    psi.push_back(std::atan2(world.x(), world.y()));
    dt.push_back(samples[i].t_s - previous_t);
    disturbed.push_back(backward[i].mag_rejected_by_both);
    previous_t = samples[i].t_s;
  }
  if (index.empty()) return;
  const DriftCorrectionParams& p = params.drift;
  for (const bool reverse : {false, true}) {
    const std::size_t n = psi.size();
    double d = psi[reverse ? n - 1 : 0], rejected_s = 0;
    for (std::size_t j = 0; j < n; ++j) {
      const std::size_t k = reverse ? n - 1 - j : j;
      const double step = reverse ? dt[k + 1 < n ? k + 1 : k] : dt[k];
      double gain = detail::lowpass_gain(step, p.tau_mag_s);
      if (disturbed[k] && rejected_s < p.mag_reject_max_s) {
        rejected_s += step;
        gain = 0;
        estimates[index[k]].status |= kStatusMagRejected;
      } else if (!disturbed[k]) {
        rejected_s = 0;
      }
      d = wrap_angle(d + gain * wrap_angle(psi[k] - d));
      psi[k] = d;
    }
  }
  // Between readings the last heading correction holds.
  double d = psi.front();
  std::size_t next = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (refused(estimates[i])) continue;
    if (next < index.size() && index[next] == i) d = psi[next++];
    estimates[i].q =
        s3::compose(s3::exp_half<double>(Eigen::Vector3d(0, 0, 0.5 * d)), estimates[i].q);
  }
}

}  // namespace

SmoothedRun smooth_forward_backward(const std::vector<ImuSample>& samples,
                                    const TrackerParams& params) {
  SmoothedRun run;
  run.estimates.reserve(samples.size());
  Tracker forward(params);
  for (const auto& s : samples) run.estimates.push_back(forward.update(s));
  run.counters = forward.counters();
  run.mode = forward.mode();
  run.final_bias = forward.params().gyro_bias_rad_s;
  if (run.mode != TrackingMode::six_d && run.mode != TrackingMode::nine_d) return run;

  std::vector<BackwardRecord> backward = run_backward(samples, params, forward);
  combine_flags(run.estimates, backward);
  fuse_biases(run.estimates, backward);
  integrate_gyro(samples, params, run.estimates);
  correct_inclination(samples, params, run.estimates);
  if (run.mode == TrackingMode::nine_d) correct_heading(samples, params, backward, run.estimates);
  return run;
}

}  // namespace imutrack
