#include "imutrack/tracker/forward_backward_smoother.hpp"

#include <algorithm>
#include <cmath>

#include "smoother_samples.hpp"
#include "smoothing_stages.hpp"

namespace imutrack {

using detail::kHasAccel;
using detail::kHasMag;
using detail::kMagRejectedByBoth;
using detail::refused;
using detail::to_double;
using detail::to_float;

namespace {

constexpr std::uint32_t kCorrectionFlags =
    kStatusAtRest | kStatusAccelRejected | kStatusMagRejected | kStatusMagReferenceReset;
static_assert((kMagRejectedByBoth & kCorrectionFlags) == 0);

// The passes' longest correction period, s (pass_params).
constexpr double kPassCorrectionPeriodS = 0.02;

// Samples to and from the spool at a time (288 kB).
constexpr std::size_t kSpoolBlockSamples = 4096;

// The passes' parameters: the live ones, but each field reading tested on its own (no low-pass
// before the test, no wait after a disturbance). A causal filter needs that hysteresis because it
// cannot see what comes next; here a reading is held only where both passes, one from each
// side, reject it. (With the live hysteresis, the readings a lagging magnetometer scatters while
// the sensor turns fast were used, and 9D offline lost 0.1–0.8° on four of the nine BROAD trials.)
TrackerParams pass_params(const TrackerParams& params) {
  TrackerParams p = params;
  // What the smoother keeps of the passes, per sample, is their bias and flags, which change
  // once per correction: offline, with no per-sample budget, they change at least every 20 ms
  // (on BROAD 07, at the live 40 ms the offline total is 0.12° worse).
  p.drift.correction_period_s = std::min(p.drift.correction_period_s, kPassCorrectionPeriodS);
  p.drift.tau_mag_test_s = 0;
  p.drift.mag_undisturbed_min_s = 0;
  return p;
}

// The sample as the passes see it: the spooled floats, as doubles.
ImuSample sample_of(const SpooledSample& r) {
  ImuSample s;
  s.t_s = r.t_s;
  s.gyro_rad_s = to_double(r.gyro_rad_s);
  if (r.has & kHasAccel) s.accel_m_s2 = to_double(r.accel_m_s2);
  if (r.has & kHasMag) s.mag_uT = to_double(r.mag_uT);
  return s;
}

}  // namespace

ForwardBackwardSmoother::ForwardBackwardSmoother(TrackerParams params,
                                                 std::unique_ptr<SmootherSpool> spool,
                                                 SmoothingLag lag)
    : params_(std::move(params)),
      lag_(lag),
      spool_(spool ? std::move(spool) : std::make_unique<MemorySpool>()),
      forward_(pass_params(params_)) {
  block_.reserve(kSpoolBlockSamples);
}

// The forward pass: the live tracker, its bias, σ and flags kept per sample.
void ForwardBackwardSmoother::add(const ImuSample& sample) {
  SpooledSample r;
  r.t_s = sample.t_s;
  r.gyro_rad_s = detail::reading_to_float(sample.gyro_rad_s);
  if (sample.accel_m_s2) r.accel_m_s2 = detail::reading_to_float(*sample.accel_m_s2);
  if (sample.mag_uT) r.mag_uT = detail::reading_to_float(*sample.mag_uT);
  r.has = static_cast<std::uint8_t>((sample.accel_m_s2 ? kHasAccel : 0) |
                                    (sample.mag_uT ? kHasMag : 0));
  const Estimate& e = forward_.update(sample_of(r));
  r.bias_rad_s = to_float(e.bias_rad_s);
  r.bias_sigma_rad_s = static_cast<float>(e.bias_sigma_rad_s);
  r.status = e.status;
  if (first_ && !refused(e.status)) {
    first_q_ = e.q;
    first_ = false;
  }
  if (size_ == 0) first_t_s_ = sample.t_s;
  block_.push_back(r);
  ++size_;
  if (block_.size() == kSpoolBlockSamples) flush();
}

void ForwardBackwardSmoother::flush() {
  spool_->append(block_);
  block_.clear();
}

void ForwardBackwardSmoother::run(const std::function<void(const Estimate&)>& emit) {
  flush();
  if (size_ == 0) return;
  counters_ = forward_.counters();
  mode_ = forward_.mode();
  final_bias_ = forward_.gyro_bias_rad_s();
  if (mode_ != TrackingMode::six_d && mode_ != TrackingMode::nine_d) {
    live_pass(emit);  // gyro mode needs no smoothing: the live tracker is the answer
    return;
  }
  backward_pass();
  smoothing_pass(emit);
}

// The live tracker over the spool, its estimates handed out.
void ForwardBackwardSmoother::live_pass(const std::function<void(const Estimate&)>& emit) {
  Tracker live(params_);
  for (std::size_t first = 0; first < size_; first += block_.size()) {
    block_.resize(std::min(kSpoolBlockSamples, size_ - first));
    spool_->read(first, block_);
    for (const SpooledSample& r : block_) emit(live.update(sample_of(r)));
  }
  counters_ = live.counters();
  mode_ = live.mode();
  final_bias_ = live.gyro_bias_rad_s();
}

// Step 1, over the spool from its end. Time t → −t, so it still increases, and body rates
// negated; the bias of the negated rates is the negated bias (ω = T (−raw − (−b)) = −T (raw − b)).
// Sample k's rate is held over (t_{k−1}, t_k], so the backward step from t_{k+1} to t_k takes
// sample k+1's rate. Each sample's flags and bias are fused with the forward pass's as the
// backward pass reaches it: a rest is one where either pass found it; the biases by inverse
// variance, b = (b_f/σ_f² + b_b/σ_b²) / (1/σ_f² + 1/σ_b²).
void ForwardBackwardSmoother::backward_pass() {
  TrackerParams reverse = pass_params(params_);
  reverse.mode = mode_;
  reverse.initial_orientation = forward_.estimate().q;
  reverse.gyro_bias_rad_s = -forward_.gyro_bias_rad_s();
  Tracker backward(reverse);
  std::array<float, 3> later_gyro{};
  bool last = true;
  for (std::size_t end = size_; end > 0;) {
    const std::size_t first = end > kSpoolBlockSamples ? end - kSpoolBlockSamples : 0;
    block_.resize(end - first);
    spool_->read(first, block_);
    for (std::size_t k = block_.size(); k-- > 0;) {
      SpooledSample& r = block_[k];
      ImuSample s = sample_of(r);
      s.t_s = -s.t_s;
      s.gyro_rad_s = -to_double(last ? r.gyro_rad_s : later_gyro);
      later_gyro = r.gyro_rad_s;
      last = false;
      const Estimate& b = backward.update(s);
      const bool both_rejected = (r.status & b.status & kStatusMagRejected) != 0;
      if (!refused(r.status)) {
        r.status = (r.status & ~kCorrectionFlags) | ((r.status | b.status) & kStatusAtRest);
      }
      if (both_rejected) r.status |= kMagRejectedByBoth;
      const double sigma_f = r.bias_sigma_rad_s, sigma_b = b.bias_sigma_rad_s;
      if (sigma_f > 0 && sigma_b > 0) {  // without bias learning both passes keep the seed
        const double wf = 1 / (sigma_f * sigma_f), wb = 1 / (sigma_b * sigma_b);
        r.bias_rad_s = to_float((wf * to_double(r.bias_rad_s) - wb * b.bias_rad_s) / (wf + wb));
        r.bias_sigma_rad_s = static_cast<float>(1 / std::sqrt(wf + wb));
      }
    }
    spool_->write(first, block_);
    end = first;
  }
}

// Steps 2–4, once over the spool from its start (smoothing_stages.hpp).
void ForwardBackwardSmoother::smoothing_pass(const std::function<void(const Estimate&)>& emit) {
  detail::SmoothingStages stages(params_, mode_ == TrackingMode::nine_d, first_t_s_, first_q_, lag_,
                                 emit);
  for (std::size_t first = 0; first < size_; first += block_.size()) {
    block_.resize(std::min(kSpoolBlockSamples, size_ - first));
    spool_->read(first, block_);
    for (const SpooledSample& r : block_) stages.push(r);
  }
  stages.finish();
  peak_window_samples_ = stages.peak_window_samples();
}

SmoothedRun smooth_forward_backward(const std::vector<ImuSample>& samples,
                                    const TrackerParams& params, const SmoothingLag& lag) {
  ForwardBackwardSmoother smoother(params, nullptr, lag);
  for (const ImuSample& s : samples) smoother.add(s);
  SmoothedRun run;
  run.estimates.reserve(samples.size());
  smoother.run([&](const Estimate& e) { run.estimates.push_back(e); });
  run.counters = smoother.counters();
  run.mode = smoother.mode();
  run.final_bias = smoother.final_bias();
  run.peak_window_samples = smoother.peak_window_samples();
  return run;
}

}  // namespace imutrack
