// HeadingFilter alone: with the sensor still its gain settles at the complementary filter's
// T / tau_mag_s; a turn moves the heading the learned scale error predicts and grows the
// variance by θ² σ_ŝ²; the scale error learned never leaves ±kMaxScaleError.
#include <gtest/gtest.h>

#include <cmath>

#include "imutrack/tracker/heading_filter.hpp"

namespace imutrack {
namespace {

using Eigen::Vector3d;

constexpr double kBlockS = 0.04;

TEST(HeadingEstimator, StillItsGainSettlesAtTheComplementaryFiltersOne) {
  const DriftCorrectionParams p;  // tau_mag_s 20
  const HeadingFilter heading(p);
  HeadingState s = heading.initial_state();
  heading.start(s);
  const Eigen::Matrix3d level = Eigen::Matrix3d::Identity();
  for (int k = 0; k < 20000; ++k) {
    const double expected = heading.predict(s, level, Vector3d::Zero(), kBlockS);
    heading.update(s, 0.0, expected, kBlockS);
  }
  // The steady state of the scalar filter with walk q = r/τ² per second and measurement r/T:
  // k² / (1 − k) = T² / τ², so k ≈ T / τ for T ≪ τ.
  const double k = heading.gain(s.variance_rad2 + heading.walk(kBlockS), kBlockS);
  const double ratio = kBlockS / p.tau_mag_s;
  EXPECT_NEAR(k * k / (1 - k), ratio * ratio, 1e-3 * ratio * ratio);
}

TEST(HeadingEstimator, ATurnMovesTheHeadingByTheScaleErrorAndGrowsItsVariance) {
  const DriftCorrectionParams p;
  const HeadingFilter heading(p);
  HeadingState s = heading.initial_state();
  s.scale_error = 0.01;
  const double theta = 1.0;  // rad about the vertical over the block
  const double variance_before = s.variance_rad2;
  const double expected =
      heading.predict(s, Eigen::Matrix3d::Identity(), Vector3d(0, 0, theta / kBlockS), kBlockS);
  EXPECT_NEAR(expected, -theta * 0.01, 1e-15);
  EXPECT_NEAR(
      s.variance_rad2 - variance_before,
      theta * theta * p.gyro_scale_uncertainty * p.gyro_scale_uncertainty + heading.walk(kBlockS),
      1e-18);
  EXPECT_NEAR(s.scale_covariance, -theta * p.gyro_scale_uncertainty * p.gyro_scale_uncertainty,
              1e-18);
}

TEST(HeadingEstimator, TheLearnedScaleErrorStaysWithinItsBound) {
  DriftCorrectionParams p;
  p.gyro_scale_uncertainty = 0.1;
  const HeadingFilter heading(p);
  HeadingState s = heading.initial_state();
  heading.start(s);
  // Turning and always seeing the field 0.5 rad off: the scale error is driven to its bound.
  for (int k = 0; k < 2000; ++k) {
    const double expected =
        heading.predict(s, Eigen::Matrix3d::Identity(), Vector3d(0, 0, 5.0), kBlockS);
    heading.update(s, expected + 0.5, expected, kBlockS);
    ASSERT_LE(std::abs(s.scale_error), HeadingFilter::kMaxScaleError);
  }
  EXPECT_EQ(std::abs(s.scale_error), HeadingFilter::kMaxScaleError);
}

}  // namespace
}  // namespace imutrack
