// why_not_at_rest: a steady turn fits as a bias to four decimals, so a rest is checked for being
// one; a rest with a large bias, or with a field disturbed while the sensor stays still, passes.
#include "imutrack/calibration/rest_check.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

namespace imutrack {
namespace {

// 20 s at 100 Hz of a sensor turning at `rate` (body frame, rad/s) from level, its gyro reading
// rate + bias with noise; gravity and a field of 20 µT north, 40 µT down, in the body frame.
std::vector<ImuSample> stream(const Eigen::Vector3d& rate, const Eigen::Vector3d& bias,
                              bool with_mag, double field_drift_rad_s = 0) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 0.002);
  const auto jitter = [&] { return Eigen::Vector3d(noise(rng), noise(rng), noise(rng)); };
  std::vector<ImuSample> out;
  for (int k = 0; k < 2000; ++k) {
    const double t = k * 0.01;
    // Body → world after turning at `rate` for t (eq. 2.7); world vectors seen in the body.
    const Eigen::Quaterniond q(Eigen::AngleAxisd(rate.norm() * t, rate.normalized()));
    const Eigen::Quaterniond drift(
        Eigen::AngleAxisd(field_drift_rad_s * t, Eigen::Vector3d::UnitZ()));
    ImuSample s;
    s.t_s = t;
    s.gyro_rad_s = rate + bias + jitter();
    s.accel_m_s2 = q.conjugate() * Eigen::Vector3d(0, 0, 9.81) + 10 * jitter();
    if (with_mag) s.mag_uT = q.conjugate() * (drift * Eigen::Vector3d(20, 0, -40)) + 100 * jitter();
    out.push_back(s);
  }
  return out;
}

const Eigen::Vector3d kNone = Eigen::Vector3d::Zero();

TEST(RestCheck, ARestPassesWithOrWithoutAMagnetometerAndWithABias) {
  EXPECT_EQ(why_not_at_rest(stream(kNone, Eigen::Vector3d(0.004, -0.002, 0.003), false)), "");
  EXPECT_EQ(why_not_at_rest(stream(kNone, Eigen::Vector3d(0.05, 0, 0.03), true)), "");
  // A bias beyond 5°/s passes where the field shows the sensor did not turn.
  EXPECT_EQ(why_not_at_rest(stream(kNone, Eigen::Vector3d(0, 0, 0.2), true)), "");
}

TEST(RestCheck, AFieldDisturbedAtRestIsNoTurn) {
  EXPECT_EQ(why_not_at_rest(stream(kNone, kNone, true, 0.01)), "");  // 11° in 20 s
}

TEST(RestCheck, ASteadyTurnIsRefusedWhateverItsAxis) {
  // About the vertical: without a magnetometer only its size tells; with one, the field.
  EXPECT_NE(why_not_at_rest(stream(Eigen::Vector3d(0, 0, 0.2), kNone, false)).find("mean rate"),
            std::string::npos);
  EXPECT_NE(why_not_at_rest(stream(Eigen::Vector3d(0, 0, 0.2), kNone, true)).find("field"),
            std::string::npos);
  EXPECT_NE(why_not_at_rest(stream(Eigen::Vector3d(0, 0, 0.02), kNone, true)).find("field"),
            std::string::npos);
  // About a horizontal axis, gravity turns: quickly it spreads, slowly it tilts.
  EXPECT_NE(why_not_at_rest(stream(Eigen::Vector3d(0.2, 0, 0), kNone, false)).find("accelerometer"),
            std::string::npos);
  EXPECT_NE(why_not_at_rest(stream(Eigen::Vector3d(0, 0.003, 0), kNone, false)).find("gravity"),
            std::string::npos);
}

TEST(RestCheck, AGyroThatVariesIsNoRest) {
  auto s = stream(kNone, kNone, false);
  for (std::size_t k = 0; k < s.size(); k += 10) s[k].gyro_rad_s.x() += 0.5;  // 10% of samples
  EXPECT_NE(why_not_at_rest(s).find("the gyro varied: 10%"), std::string::npos)
      << why_not_at_rest(s);
}

}  // namespace
}  // namespace imutrack
