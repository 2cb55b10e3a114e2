// Offline orientation over a whole log (`imutrack replay --offline`): what a causal filter cannot
// do, a smoother can, because it sees what comes after each sample as well as what came before.
//
//   1. gyro bias   the live tracker runs forward, then backward (time reversed, rates negated);
//                  each pass's bias estimate comes with its uncertainty σ (the Kalman filter's,
//                  estimate.hpp), and the two are fused sample by sample by inverse variance:
//                  b = (b_f/σ_f² + b_b/σ_b²) / (1/σ_f² + 1/σ_b²). A rest at the end of the log
//                  thus teaches the bias to the motion before it.
//   2. gyro        the rates, less the fused bias, integrated on S³ (eq. 2.7) from the forward
//                  pass's first orientation: an orientation that drifts only by what is left of
//                  the bias, in a frame that is inertial but for that drift.
//   3. inclination the specific force in that frame is low-passed forward and then backward (the
//                  live filter's Butterworth, τ_accel, run both ways: zero phase, so no lag), and
//                  the orientation is turned, about a horizontal axis, so that the filtered force
//                  points up. Forces whose filtered norm departs from g are not used, as live.
//   4. heading     (9D) the magnetometer's heading disagreement ψ (drift_correction.hpp) is
//                  low-passed forward and backward over τ_mag, held where both passes rejected
//                  the field as disturbed, and applied about the vertical.
//
// Each step is a filter of the live tracker's run both ways, so the defaults and their meaning are
// the live ones. VQF's offline estimator is built on the same idea (Laidig & Seel 2023).
//
// Memory: the smoother's own is bounded, whatever the log's length. What it must hold whole (the
// backward pass starts at the log's end) goes to a SmootherSpool: the readings and per sample
// the forward pass's bias, σ and flags, SpooledSample's 72 bytes, in memory or on disk as the
// caller chooses. Steps 2–4 then run once, front to back, and hand each estimate out as it is
// final: the backward half of each zero-phase filter runs over a window that reaches
// SmoothingLag::time_constants of its τ past the samples it hands on (10: what the backward filter
// started from at the window's end has shrunk by e⁻¹⁰ = 4.5·10⁻⁵ by them). The windows hold up to
// 4 such lags of the force and 2 of the heading (smoothing_stages.cpp): 520 s of samples with the
// defaults, and never more than max_window_samples each.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <vector>

#include "imutrack/tracker/estimate.hpp"
#include "imutrack/tracker/imu_sample.hpp"
#include "imutrack/tracker/smoother_spool.hpp"
#include "imutrack/tracker/tracker.hpp"

namespace imutrack {

/// How far past a sample the zero-phase filters look before they hand it on (see above).
struct SmoothingLag {
  double time_constants = 10;  ///< of each filter's τ (τ_accel, τ_mag)
  std::size_t max_window_samples = std::size_t{1} << 19;  ///< per window, whatever the rate
};

class ForwardBackwardSmoother {
 public:
  /// The samples go to `spool` (in memory when null).
  explicit ForwardBackwardSmoother(TrackerParams params,
                                   std::unique_ptr<SmootherSpool> spool = nullptr,
                                   SmoothingLag lag = {});

  /// Runs the forward pass over a sample (time increasing) and spools it. Readings beyond a
  /// float's range keep their sign at its limit, so the passes refuse them as the live tracker
  /// does. Throws what the spool throws.
  void add(const ImuSample& sample);
  std::size_t size() const { return size_; }

  /// Runs the passes and hands each sample's estimate to emit, in order; once. In gyro mode the
  /// forward pass is handed out as it is (there is nothing to smooth against). bias_rad_s and
  /// bias_sigma_rad_s are the fused ones; kStatusAtRest is set where either pass found a rest,
  /// kStatusAccelRejected and kStatusMagRejected where the smoother held off. A refused sample
  /// gets its refusal flag and the estimate before it; inclination_error_deg,
  /// heading_error_deg and gyro_scale_error, which describe the live filter, are 0. Throws what
  /// the spool throws.
  void run(const std::function<void(const Estimate&)>& emit);

  const TrackerCounters& counters() const { return counters_; }  ///< of the forward pass
  TrackingMode mode() const { return mode_; }
  const Eigen::Vector3d& final_bias() const { return final_bias_; }  ///< forward, raw units
  /// The most samples the lag windows held at once during run(): the smoother's memory beside
  /// the spool's, StagedSample's 176 bytes each.
  std::size_t peak_window_samples() const { return peak_window_samples_; }

 private:
  void flush();
  void live_pass(const std::function<void(const Estimate&)>& emit);
  void backward_pass();
  void smoothing_pass(const std::function<void(const Estimate&)>& emit);

  TrackerParams params_;
  SmoothingLag lag_;
  std::unique_ptr<SmootherSpool> spool_;
  std::vector<SpooledSample> block_;  ///< samples on their way to and from the spool
  std::size_t size_ = 0;
  Tracker forward_;  ///< the forward pass, run as the samples are added

  TrackerCounters counters_;
  TrackingMode mode_ = TrackingMode::gyro;
  Eigen::Vector3d final_bias_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond first_q_ = Eigen::Quaterniond::Identity();  ///< forward, first unrefused
  bool first_ = true;
  double first_t_s_ = 0;
  std::size_t peak_window_samples_ = 0;
};

struct SmoothedRun {
  /// One per sample, in order (see ForwardBackwardSmoother::run).
  std::vector<Estimate> estimates;
  TrackerCounters counters;  ///< of the forward pass
  TrackingMode mode = TrackingMode::gyro;
  Eigen::Vector3d final_bias = Eigen::Vector3d::Zero();  ///< forward pass, raw units
  std::size_t peak_window_samples = 0;                   ///< see ForwardBackwardSmoother
};

/// Smooths `samples` (time increasing) with `params`, all estimates kept: for tests and short
/// logs (replay streams through ForwardBackwardSmoother instead).
SmoothedRun smooth_forward_backward(const std::vector<ImuSample>& samples,
                                    const TrackerParams& params, const SmoothingLag& lag = {});

}  // namespace imutrack
