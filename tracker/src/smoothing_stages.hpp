// The smoother's steps 2–4 (forward_backward_smoother.hpp), run once front to back over the
// samples with their fused bias, in constant memory: each zero-phase filter's backward half runs
// over a window that reaches a fixed lag past the samples it hands on, so that what it started
// from at the window's end has died out by them.
#pragma once

#include <Eigen/Geometry>
#include <cstddef>
#include <functional>

#include "imutrack/tracker/forward_backward_smoother.hpp"
#include "imutrack/tracker/gyro_integrator.hpp"
#include "imutrack/tracker/inclination_correction.hpp"
#include "imutrack/tracker/smoother_spool.hpp"
#include "imutrack/tracker/vector_lowpass.hpp"
#include "lag_window.hpp"

namespace imutrack::detail {

// A sample on its way through the stages: what every stage needs of it. The windows' items are
// left uninitialised when made (push() fills in every field), so the fields have no defaults.
struct StagedSample {
  double t_s;
  double clock_s;  ///< the latest finite time up to it: what the lags are measured on
  Eigen::Quaterniond q;
  Eigen::Vector3d omega_rad_s;
  std::array<float, 3> bias_rad_s;
  float bias_sigma_rad_s;
  std::uint32_t status;
  std::uint8_t has;
};

// In the first window: in the gyro's frame, its force low-passed forward.
struct GyroFrameSample : StagedSample {
  std::array<float, 3> mag_uT;
  std::array<float, 3> forward_force, force;  ///< step 3's specific force, world, m/s²
};

// In the second window (9D): levelled, its heading disagreement low-passed forward.
struct LevelledSample : StagedSample {
  float forward_psi, psi;  ///< step 4's heading disagreement, rad
};

class SmoothingStages {
 public:
  /// first_t_s: the log's first sample's time; first_q: the forward pass's first orientation.
  SmoothingStages(const TrackerParams& params, bool nine_d, double first_t_s,
                  const Eigen::Quaterniond& first_q, const SmoothingLag& lag,
                  const std::function<void(const Estimate&)>& emit);

  /// The next sample, in order, its bias and flags fused.
  void push(const SpooledSample& sample);
  /// No more samples: hands out what the windows still hold.
  void finish();

  std::size_t peak_window_samples() const { return gyro_frame_.peak() + levelled_.peak(); }

 private:
  void into_gyro_frame(const SpooledSample& sample);
  void force_backward(bool all);
  void level(GyroFrameSample& s);
  void heading_backward(bool all);
  void hand_out(const StagedSample& s, float psi);
  template <typename Item>
  std::size_t final_count(LagWindow<Item>& window, double lag_s, bool all) const;

  const TrackerParams& params_;
  const bool nine_d_;
  const double force_lag_s_, heading_lag_s_;
  const std::size_t max_window_samples_;
  const std::function<void(const Estimate&)>& emit_;
  const ForceNormTest limits_;
  const bool scaled_gyro_;

  // Step 2 and step 3's forward filter.
  GyroIntegrator integrator_;
  double clock_s_;
  double previous_t_s_ = 0;
  VectorLowpass force_filter_;
  double force_filter_dt_s_ = 0, previous_force_t_s_;
  LagWindow<GyroFrameSample> gyro_frame_;
  double last_final_force_t_s_;  ///< the latest sample with a force handed on, for the lag's dt

  // Step 3's levelling, and step 4's forward filter.
  Eigen::Quaterniond leveling_ = Eigen::Quaterniond::Identity();
  unsigned leveling_steps_ = 0;
  double rejected_s_ = 0, previous_level_t_s_;
  bool heading_started_ = false;
  double heading_rad_ = 0, previous_field_t_s_;
  LagWindow<LevelledSample> levelled_;
  double last_final_field_t_s_;

  // Handing out.
  Estimate estimate_;
  double held_heading_rad_ = 0;
  bool heading_known_ = false;
  std::size_t sequence_ = 0;
};

}  // namespace imutrack::detail
