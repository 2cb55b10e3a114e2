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
// Memory: the smoother keeps kBytesPerSample per sample, whatever the log's length: the time as
// a double, the readings as floats (24-bit mantissas: more than any IMU's 16-bit samples), and
// per sample the fused bias, its σ, the flags, the specific force of step 3 and the heading
// disagreement of step 4, all as floats (the arithmetic is in double). The orientation of steps
// 2 and 3 is not kept: each later pass integrates the gyro again (the same inputs, the same
// orientation to the last bit), and the estimates are handed out one by one as the last pass
// makes them. A day at 1 kHz (86.4 million samples) needs about 7 GB.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <vector>

#include "imutrack/tracker/estimate.hpp"
#include "imutrack/tracker/imu_sample.hpp"
#include "imutrack/tracker/tracker.hpp"

namespace imutrack {

class ForwardBackwardSmoother {
 public:
  /// Bytes kept per sample added (see above).
  static constexpr std::size_t kBytesPerSample = 8 + 3 * 12 + 1 + 12 + 4 + 4 + 12 + 4;

  explicit ForwardBackwardSmoother(TrackerParams params) : params_(std::move(params)) {}

  /// Keeps a sample (time increasing) for the passes. Readings beyond a float's range keep their
  /// sign at its limit, so the passes refuse them as the live tracker does.
  void add(const ImuSample& sample);
  std::size_t size() const { return t_s_.size(); }

  /// Runs the passes and hands each sample's estimate to emit, in order; once. In gyro mode the
  /// forward pass is handed out as it is (there is nothing to smooth against). bias_rad_s and
  /// bias_sigma_rad_s are the fused ones; kStatusAtRest is set where either pass found a rest,
  /// kStatusAccelRejected and kStatusMagRejected where the smoother held off. A refused sample
  /// gets its refusal flag and the estimate before it; inclination_error_deg,
  /// heading_error_deg and gyro_scale_error, which describe the live filter, are 0.
  void run(const std::function<void(const Estimate&)>& emit);

  const TrackerCounters& counters() const { return counters_; }  ///< of the forward pass
  TrackingMode mode() const { return mode_; }
  const Eigen::Vector3d& final_bias() const { return final_bias_; }  ///< forward, raw units

 private:
  using Float3 = std::array<float, 3>;
  ImuSample sample(std::size_t i) const;
  void forward_pass(const std::function<void(const Estimate&)>* emit);
  void backward_pass();
  template <typename Visit>
  void integrate_gyro(Visit&& visit) const;
  void filter_force();
  template <typename Visit>
  void level(Visit&& visit);
  void filter_heading();
  TrackerParams pass_params() const;

  TrackerParams params_;
  // The samples, in deques: they grow without a reallocation's copy (a vector's would need the
  // old and the new array at once, up to three times the log).
  std::deque<double> t_s_;
  std::deque<Float3> gyro_, accel_, mag_;
  std::deque<std::uint8_t> has_;  ///< kHasAccel, kHasMag; kForce, kField once found usable
  // Per sample, the passes' results.
  std::vector<Float3> bias_;
  std::vector<float> sigma_;
  std::vector<std::uint32_t> status_;
  std::vector<Float3> force_;  ///< step 3: the specific force in the gyro's frame, filtered
  std::vector<float> psi_;     ///< step 4: the heading disagreement, filtered, rad

  TrackerCounters counters_;
  TrackingMode mode_ = TrackingMode::gyro;
  Eigen::Vector3d final_bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d backward_seed_bias_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond backward_start_ = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond first_q_ = Eigen::Quaterniond::Identity();  ///< forward, first unrefused
};

struct SmoothedRun {
  /// One per sample, in order (see ForwardBackwardSmoother::run).
  std::vector<Estimate> estimates;
  TrackerCounters counters;  ///< of the forward pass
  TrackingMode mode = TrackingMode::gyro;
  Eigen::Vector3d final_bias = Eigen::Vector3d::Zero();  ///< forward pass, raw units
};

/// Smooths `samples` (time increasing) with `params`, all estimates kept: for tests and short
/// logs (replay streams through ForwardBackwardSmoother instead).
SmoothedRun smooth_forward_backward(const std::vector<ImuSample>& samples,
                                    const TrackerParams& params);

}  // namespace imutrack
