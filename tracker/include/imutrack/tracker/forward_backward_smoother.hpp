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
#pragma once

#include <vector>

#include "imutrack/tracker/estimate.hpp"
#include "imutrack/tracker/imu_sample.hpp"
#include "imutrack/tracker/tracker.hpp"

namespace imutrack {

struct SmoothedRun {
  /// One per sample, in order; refused samples keep the forward pass's estimate and flags.
  /// bias_rad_s and bias_sigma_rad_s are the fused ones; kStatusAtRest is set where either pass
  /// found a rest, kStatusAccelRejected and kStatusMagRejected where the smoother held off.
  std::vector<Estimate> estimates;
  TrackerCounters counters;  ///< of the forward pass
  TrackingMode mode = TrackingMode::gyro;
  Eigen::Vector3d final_bias = Eigen::Vector3d::Zero();  ///< forward pass, raw units
};

/// Smooths `samples` (time increasing) with `params`. In gyro mode the forward pass is returned
/// as it is (there is nothing to smooth against).
SmoothedRun smooth_forward_backward(const std::vector<ImuSample>& samples,
                                    const TrackerParams& params);

}  // namespace imutrack
