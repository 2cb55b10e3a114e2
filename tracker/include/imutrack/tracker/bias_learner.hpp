// The drift correction's gyro bias learner. At rest (RestDetector) a scalar Kalman filter per axis
// takes the block's mean rate as a measurement of the bias left; while moving, the correction
// seen in the body frame, −R⁻¹ δ, is what the remaining bias costs, and feeds the bias with time
// constant tau_motion_bias_s (the integral term of a complementary filter). The learned offset
// stays within bias_limit_rad_s of the seed; its variance grows with the bias's random walk.
#pragma once

#include <Eigen/Geometry>

#include "imutrack/tracker/correction_block.hpp"
#include "imutrack/tracker/drift_correction_params.hpp"
#include "imutrack/tracker/rest_detector.hpp"

namespace imutrack {

struct BiasState {
  Eigen::Vector3d offset_rad_s = Eigen::Vector3d::Zero();  ///< learned, on top of the seed
  double variance = 0;                                     ///< (rad/s)², per axis
};

class BiasLearner {
 public:
  explicit BiasLearner(const DriftCorrectionParams& params);

  /// The state a stream starts from: no offset, the variance of bias_sigma_init_rad_s.
  BiasState initial_state() const;

  /// After a block and its correction δ (world frame, rad): `rest` as RestDetector left it
  /// (up measured again when a step of the bias is taken), `accel_rejected` when the block's
  /// force was no measure of up (its correction then says nothing of the bias).
  void learn(BiasState& s, RestState& rest, const Eigen::Matrix3d& body_to_world,
             const Eigen::Vector3d& delta, const CorrectionBlock& block,
             const Eigen::Vector3d& gyro_mean, bool accel_rejected) const;

 private:
  double walk_rad_s_sqrt_s_;  ///< bias_random_walk_rad_s_sqrt_s
  double tau_rest_filter_s_;
  double tau_motion_bias_s_;
  double motion_rate_hz_;  ///< 1 / tau_motion_bias_s (0: not learned while moving), 1/s
  double limit_rad_s_;     ///< bias_limit_rad_s
  double sigma_init_rad_s_;
};

}  // namespace imutrack
