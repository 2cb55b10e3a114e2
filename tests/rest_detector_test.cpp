// RestDetector alone: rest after rest_min_s of steady blocks at a low rate, the noise measured
// about the low-passed rate (never below its floor), and a step of the bias told from a turn.
#include "imutrack/tracker/rest_detector.hpp"

#include <gtest/gtest.h>

namespace imutrack {
namespace {

using Eigen::Vector3d;

constexpr double kBlockS = 0.04;

// A block of 4 samples at `rate`, steady or not, whose rates deviate by `deviation` (rad/s) from
// the low-passed one.
CorrectionBlock block_of(const Vector3d& rate, bool steady, double deviation = 0.0) {
  CorrectionBlock b;
  b.duration_s = kBlockS;
  b.samples = 4;
  b.gyro_sum_rad_s = 4 * rate;
  b.steady = steady;
  b.gyro_deviation2_sum = 4 * deviation * deviation;
  return b;
}

TEST(RestDetector, RestComesAfterRestMinOfSteadyBlocksAndGoesWithOneThatIsNot) {
  const DriftCorrectionParams p;  // rest_min_s 1.5
  RestDetector rest(p);
  rest.set_interval(kBlockS);
  RestState s = rest.initial_state();
  const Vector3d still(0.001, 0, 0), up(0, 0, 9.81);
  rest.reference(s, still, &up);
  int blocks = 0;
  while (!s.at_rest && blocks < 1000) {
    rest.update(s, block_of(still, true), still, &up);
    ++blocks;
  }
  EXPECT_EQ(blocks, static_cast<int>(std::ceil(p.rest_min_s / kBlockS - 1e-9)));
  rest.update(s, block_of(still, false), still, &up);
  EXPECT_FALSE(s.at_rest);
  EXPECT_EQ(s.steady_s, 0.0);
  // Steady but turning faster than rest_gyro_rad_s (once the low-pass has seen it): no rest.
  RestState turning = rest.initial_state();
  const Vector3d slow_turn(0, 0, 2 * p.rest_gyro_rad_s);
  rest.reference(turning, slow_turn, &up);
  for (int k = 0; k < 200; ++k) rest.update(turning, block_of(slow_turn, true), slow_turn, &up);
  EXPECT_FALSE(turning.at_rest);
}

TEST(RestDetector, TheNoiseIsMeasuredAtRestAndNeverBelowItsFloor) {
  const DriftCorrectionParams p;
  RestDetector rest(p);
  rest.set_interval(kBlockS);
  RestState s = rest.initial_state();
  EXPECT_DOUBLE_EQ(s.gyro_noise_variance, p.gyro_noise_floor_rad_s * p.gyro_noise_floor_rad_s);
  const Vector3d still = Vector3d::Zero(), up(0, 0, 9.81);
  rest.reference(s, still, &up);
  // Per-axis deviation variance: Σ|ω − ω̄|² / (3 n) = deviation² / 3.
  const double deviation = 0.003;
  for (int k = 0; k < 2000; ++k) rest.update(s, block_of(still, true, deviation), still, &up);
  EXPECT_NEAR(s.gyro_noise_variance, deviation * deviation / 3, 1e-3 * deviation * deviation);
  for (int k = 0; k < 2000; ++k) rest.update(s, block_of(still, true, 0.0), still, &up);
  EXPECT_NEAR(s.gyro_noise_variance, p.gyro_noise_floor_rad_s * p.gyro_noise_floor_rad_s, 1e-12);
}

TEST(RestDetector, AStepOfTheBiasIsToldFromASlowTurn) {
  RestState s;
  s.accel_lowpass_m_s2 = Vector3d(0, 0, 9.81);
  s.up_measured = Vector3d::UnitZ();
  // The gyro says up turned by 10 mrad; the accelerometer says it did not: a bias.
  s.up_predicted = Vector3d(0.01, 0, 1).normalized();
  EXPECT_TRUE(RestDetector::bias_has_stepped(s));
  // The accelerometer followed: a real turn.
  s.accel_lowpass_m_s2 = 9.81 * s.up_predicted;
  EXPECT_FALSE(RestDetector::bias_has_stepped(s));
  // Too small a turn to tell (1 mrad, below the accelerometer's noise).
  s.accel_lowpass_m_s2 = Vector3d(0, 0, 9.81);
  s.up_predicted = Vector3d(0.001, 0, 1).normalized();
  EXPECT_FALSE(RestDetector::bias_has_stepped(s));
  RestDetector::measure_up_again(s);
  EXPECT_EQ(s.up_predicted, Vector3d::UnitZ());
}

}  // namespace
}  // namespace imutrack
