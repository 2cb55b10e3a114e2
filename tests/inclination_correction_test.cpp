// InclinationCorrection alone: a tilted estimate is turned back towards the accelerometer's up
// about a horizontal axis only, and a force whose norm gravity cannot give is refused for at most
// accel_reject_max_s.
#include "imutrack/tracker/inclination_correction.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace imutrack {
namespace {

using Eigen::Vector3d;

constexpr double kBlockS = 0.04;

TEST(InclinationCorrection, ATiltIsCorrectedAboutAHorizontalAxisTowardsTheMeasuredUp) {
  const DriftCorrectionParams p;
  const InclinationCorrection inclination(p);
  InclinationState s;
  inclination.set_interval(s, kBlockS);
  // The estimate is tilted 0.1 rad about x: gravity, measured level in the body, looks tilted.
  const double tilt = 0.1;
  const Eigen::Matrix3d body_to_world =
      Eigen::AngleAxisd(tilt, Vector3d::UnitX()).toRotationMatrix();
  const Vector3d measured(0, 0, p.gravity_m_s2);
  bool rejected = false;
  Vector3d delta = Vector3d::Zero();
  for (int k = 0; k < 500; ++k)
    delta = inclination.correct(s, body_to_world, measured, kBlockS, rejected);
  EXPECT_FALSE(rejected);
  EXPECT_NEAR(s.error_rad, tilt, 1e-12);
  EXPECT_EQ(delta.z(), 0.0) << "heading untouched";
  // Once the low-pass has settled on the force, δ closes the whole tilt, about −x.
  EXPECT_NEAR(delta.x(), -tilt, 1e-9);
  EXPECT_NEAR(delta.y(), 0.0, 1e-12);
}

TEST(InclinationCorrection, AForceGravityCannotGiveIsRefusedForABoundedTime) {
  DriftCorrectionParams p;
  p.accel_reject_max_s = 1.0;
  const InclinationCorrection inclination(p);
  const ForceNormTest test(p);
  EXPECT_FALSE(test.accelerating(Vector3d(0, 0, p.gravity_m_s2)));
  EXPECT_TRUE(test.accelerating(Vector3d(0, 0, p.gravity_m_s2 + 1.01 * p.accel_reject_m_s2)));
  EXPECT_TRUE(test.accelerating(Vector3d(0, 0, p.gravity_m_s2 - 1.01 * p.accel_reject_m_s2)));

  InclinationState s;
  inclination.set_interval(s, kBlockS);
  const Eigen::Matrix3d tilted = Eigen::AngleAxisd(0.05, Vector3d::UnitY()).toRotationMatrix();
  const Vector3d lifting(0, 0, 2 * p.gravity_m_s2);  // a lift at 1 g: the norm is twice g's
  int refused = 0;
  for (int k = 0; k < 100; ++k) {
    bool rejected = false;
    const Vector3d delta = inclination.correct(s, tilted, lifting, kBlockS, rejected);
    if (rejected) {
      ++refused;
      EXPECT_EQ(delta, Vector3d::Zero());
    }
  }
  // 1 s of 40 ms blocks refused, then the force is used all the same.
  EXPECT_EQ(refused, 25);
  EXPECT_GE(s.rejected_s, p.accel_reject_max_s);
}

}  // namespace
}  // namespace imutrack
