// ?BIAS: the mean of the next rest_s of gyro samples, applied only when the sensor was still.
#include "imutrack/daemon/bias_request.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace imutrack::daemon {
namespace {

ImuSample gyro_at(double t_s, const Eigen::Vector3d& omega_rad_s) {
  ImuSample s;
  s.t_s = t_s;
  s.gyro_rad_s = omega_rad_s;
  return s;
}

TEST(BiasRequest, AStillWindowGivesItsMeanOnceAndOnlyWhenAsked) {
  BiasRequest bias(2.0, 0.01);
  const Eigen::Vector3d b(0.003, -0.002, 0.001);
  EXPECT_FALSE(bias.running());
  EXPECT_FALSE(bias.add(gyro_at(0.0, b))) << "nothing was asked";
  bias.ask();
  bias.ask();  // asked twice: one estimate
  EXPECT_TRUE(bias.running());
  std::optional<BiasEstimate> answer;
  int answers = 0;
  const double dt_s = 1.0 / 64;  // exact in binary: the window's ends fall on samples
  for (int k = 1; k <= 400; ++k) {
    // Noise of ±0.001 rad/s about the bias, alternating.
    const double noise = (k % 2 ? 1 : -1) * 0.001;
    if (auto e = bias.add(gyro_at(k * dt_s, b + Eigen::Vector3d::Constant(noise)))) {
      answer = e;
      ++answers;
    }
  }
  ASSERT_EQ(answers, 1);
  EXPECT_TRUE(answer->still);
  EXPECT_EQ(answer->refusal, "");
  EXPECT_EQ(answer->samples, 129u);  // 1/64 s to 2 + 1/64 s, the window's ends included
  // 65 samples at +0.001 and 64 at -0.001 about the bias.
  EXPECT_LT((answer->mean_rad_s - (b + Eigen::Vector3d::Constant(0.001 / 129))).norm(), 1e-12);
  EXPECT_NEAR(answer->stddev_rad_s.x(), 0.001, 1e-5);
  EXPECT_FALSE(bias.running());
}

TEST(BiasRequest, AMovingOrShortWindowIsRefusedWithTheReason) {
  BiasRequest moving(1.0, 0.01);
  moving.ask();
  std::optional<BiasEstimate> answer;
  for (int k = 0; k <= 120 && !answer; ++k) {
    answer = moving.add(gyro_at(k * 0.01, Eigen::Vector3d(0.5 * std::sin(k * 0.1), 0, 0)));
  }
  ASSERT_TRUE(answer);
  EXPECT_FALSE(answer->still);
  EXPECT_EQ(answer->refusal.rfind("not at rest: the gyro varied more than 0.01", 0), 0u)
      << answer->refusal;

  BiasRequest sparse(1.0, 0.01);  // a window with five samples in it
  sparse.ask();
  answer.reset();
  for (int k = 0; k <= 6 && !answer; ++k) answer = sparse.add(gyro_at(k * 0.25, {0, 0, 0}));
  ASSERT_TRUE(answer);
  EXPECT_FALSE(answer->still);
  EXPECT_EQ(answer->refusal, "too few samples");
}

}  // namespace
}  // namespace imutrack::daemon
