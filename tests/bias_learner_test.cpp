// BiasLearner alone: at rest the blocks' mean rates are averaged into the bias as a Kalman filter
// would; while moving, the correction's rate in the body frame feeds it over tau_motion_bias_s;
// never beyond bias_limit_rad_s.
#include "imutrack/tracker/bias_learner.hpp"

#include <gtest/gtest.h>

namespace imutrack {
namespace {

using Eigen::Vector3d;

CorrectionBlock block_at(const Vector3d& rate) {
  CorrectionBlock b;
  b.duration_s = 0.04;
  b.samples = 4;
  b.gyro_sum_rad_s = 4 * rate;
  return b;
}

TEST(BiasLearner, AtRestTheMeanRateBecomesTheBiasAndItsVarianceShrinks) {
  const DriftCorrectionParams p;
  const BiasLearner learner(p);
  BiasState s = learner.initial_state();
  EXPECT_DOUBLE_EQ(s.variance, p.bias_sigma_init_rad_s * p.bias_sigma_init_rad_s);
  RestState rest;
  rest.at_rest = true;
  rest.gyro_noise_variance = 1e-6;  // (1 mrad/s)² a sample
  const Vector3d bias(0.002, -0.001, 0.0005);
  // The rate left is the bias less what was learned: the tracker subtracts the learned offset.
  for (int k = 0; k < 500; ++k) {
    const Vector3d left = bias - s.offset_rad_s;
    rest.gyro_lowpass_rad_s = left;
    learner.learn(s, rest, Eigen::Matrix3d::Identity(), Vector3d::Zero(), block_at(left), left,
                  false);
  }
  EXPECT_LT((s.offset_rad_s - bias).norm(), 1e-7);
  EXPECT_LT(s.variance, 1e-8);
}

TEST(BiasLearner, WhileMovingTheCorrectionsRateFeedsItUnlessTheForceWasRejected) {
  DriftCorrectionParams p;
  p.tau_motion_bias_s = 100;
  const BiasLearner learner(p);
  RestState moving;  // not at rest
  BiasState s = learner.initial_state();
  // A correction of δ (world frame) with the body aligned: a bias of −δ / τ is what it costs.
  const Vector3d delta(1e-3, -2e-3, 0);
  learner.learn(s, moving, Eigen::Matrix3d::Identity(), delta, block_at(Vector3d::Zero()),
                Vector3d::Zero(), false);
  EXPECT_LT((s.offset_rad_s + delta / 100).norm(), 1e-15);
  BiasState rejected = learner.initial_state();
  learner.learn(rejected, moving, Eigen::Matrix3d::Identity(), delta, block_at(Vector3d::Zero()),
                Vector3d::Zero(), true);
  EXPECT_EQ(rejected.offset_rad_s, Vector3d::Zero());
}

TEST(BiasLearner, TheOffsetStaysWithinItsLimit) {
  const DriftCorrectionParams p;  // bias_limit_rad_s 0.035
  const BiasLearner learner(p);
  BiasState s = learner.initial_state();
  RestState rest;
  rest.at_rest = true;
  rest.gyro_noise_variance = 1e-6;
  const Vector3d far(0.5, -0.5, 0);
  for (int k = 0; k < 100; ++k) {
    rest.gyro_lowpass_rad_s = far;
    learner.learn(s, rest, Eigen::Matrix3d::Identity(), Vector3d::Zero(), block_at(far), far,
                  false);
  }
  EXPECT_DOUBLE_EQ(s.offset_rad_s.x(), p.bias_limit_rad_s);
  EXPECT_DOUBLE_EQ(s.offset_rad_s.y(), -p.bias_limit_rad_s);
  EXPECT_LE(s.variance, p.bias_sigma_init_rad_s * p.bias_sigma_init_rad_s);
}

}  // namespace
}  // namespace imutrack
