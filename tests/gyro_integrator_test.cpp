#include "imutrack/tracker/gyro_integrator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <ostream>
#include <random>

#include "support/synthetic_motion.hpp"

namespace imutrack {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

double angle_between_rad(const Quaterniond& a, const Quaterniond& b) {
  return s3::rotation_angle(a, b);
}

// The factor ½ of eq. 2.5: a body turning at 90 °/s for one second has turned 90°, not 45° or 180°.
TEST(GyroIntegrator, QuarterTurnAtNinetyDegreesPerSecondIsAQuarterTurn) {
  GyroIntegrator integrator;
  const Vector3d omega(0, 0, std::numbers::pi / 2);  // rad/s about body z
  for (int k = 0; k < 100; ++k) integrator.step(omega, 0.01);
  const Quaterniond& q = integrator.orientation();
  EXPECT_NEAR(s3::rotation_angle(q), std::numbers::pi / 2, 1e-12);
  // Body x now points along world y (eq. 2.4).
  EXPECT_LT((q * Vector3d::UnitX() - Vector3d::UnitY()).norm(), 1e-12);
}

// The gyro measures in the body frame, so increments compose on the right: turn 90° about body z,
// then 90° about body x (now along world y): body x ends along world y, body y along world z.
TEST(GyroIntegrator, RatesAreInTheBodyFrame) {
  GyroIntegrator integrator;
  integrator.step(Vector3d(0, 0, std::numbers::pi / 2), 1.0);
  integrator.step(Vector3d(std::numbers::pi / 2, 0, 0), 1.0);
  const Quaterniond& q = integrator.orientation();
  EXPECT_LT((q * Vector3d::UnitX() - Vector3d::UnitY()).norm(), 1e-12);
  EXPECT_LT((q * Vector3d::UnitY() - Vector3d::UnitZ()).norm(), 1e-12);
}

}  // namespace

void PrintTo(IntegratorOrder o, std::ostream* os) {
  *os << (o == IntegratorOrder::first ? "first" : "second");
}

namespace {

class ConstantRate : public ::testing::TestWithParam<IntegratorOrder> {};

TEST_P(ConstantRate, MillionStepsAreExactTo1e12Radians) {
  // 1e6 steps at 1 kHz: 1000 s of a steady turn about a skew axis, several hundred revolutions.
  const Vector3d omega = Vector3d(0.3, -1.1, 0.7);
  const double dt = 1e-3;
  const long steps = 1'000'000;
  const Quaterniond q0 = s3::exp_half<double>(Vector3d(0.2, 0.1, -0.4));
  GyroIntegrator integrator(GetParam(), q0);
  for (long k = 0; k < steps; ++k) integrator.step(omega, dt);
  // Closed form: exp of the whole angle, reduced modulo one full S³ period (|v| mod 2π).
  const double total_half_angle = omega.norm() * dt * static_cast<double>(steps) / 2;
  const double reduced = std::fmod(total_half_angle, 2 * std::numbers::pi);
  const Quaterniond expected = q0 * s3::exp_half<double>(omega.normalized() * reduced);
  EXPECT_LT(angle_between_rad(integrator.orientation(), expected), 1e-12);
  EXPECT_NEAR(integrator.orientation().norm(), 1.0, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(BothOrders, ConstantRate,
                         ::testing::Values(IntegratorOrder::first, IntegratorOrder::second));

// Orientation error after integrating interval-averaged coning samples, against the closed form.
double coning_error_rad(IntegratorOrder order, double rate_hz, double duration_s) {
  const testing::ConingMotion motion{.half_cone_rad = 0.2, .cone_rate_rad_s = 2 * std::numbers::pi};
  const auto samples = testing::coning_samples(motion, rate_hz, duration_s);
  GyroIntegrator integrator(order, motion.orientation(0.0));
  for (std::size_t k = 1; k < samples.size(); ++k) {
    integrator.step(samples[k].gyro_rad_s, samples[k].t_s - samples[k - 1].t_s);
  }
  return angle_between_rad(integrator.orientation(), motion.orientation(samples.back().t_s));
}

TEST(Coning, SecondOrderIsAtLeastTenTimesMoreAccurateAt100Hz) {
  const double first = coning_error_rad(IntegratorOrder::first, 100.0, 10.0);
  const double second = coning_error_rad(IntegratorOrder::second, 100.0, 10.0);
  std::printf(
      "coning, 1 Hz cone of 0.2 rad, 10 s at 100 Hz: first order %.3e rad, second %.3e rad\n",
      first, second);
  // First order drifts about the cone axis (the classic coning error); second order removes it.
  EXPECT_GT(first, 1e-4);
  EXPECT_LT(second * 10, first);
}

TEST(Coning, BothOrdersConvergeWithRateAndSecondOrderFaster) {
  const double first_100 = coning_error_rad(IntegratorOrder::first, 100.0, 10.0);
  const double first_1k = coning_error_rad(IntegratorOrder::first, 1000.0, 10.0);
  const double second_100 = coning_error_rad(IntegratorOrder::second, 100.0, 10.0);
  const double second_1k = coning_error_rad(IntegratorOrder::second, 1000.0, 10.0);
  std::printf("coning at 1 kHz: first order %.3e rad, second %.3e rad\n", first_1k, second_1k);
  // Drift rate ∝ Δt² for first order (×100 better for ×10 rate); second order is better still.
  EXPECT_NEAR(first_100 / first_1k, 100.0, 10.0);
  EXPECT_GT(second_100 / second_1k, 100.0);
  EXPECT_LT(second_1k, first_1k / 100);
}

// The norm is checked every kNormCheckInterval steps against a tightened tolerance; that is only
// safe if one step moves |q|² by less than kMaxSquaredNormDriftPerStep. Check both, on fast random
// rotations and both orders.
TEST(GyroIntegrator, NormNeverDriftsBeyondTheToleranceBetweenChecks) {
  std::mt19937 rng(5);
  std::normal_distribution<double> rate(0.0, 20.0);  // rad/s: violent motion, every exp() tier
  for (auto order : {IntegratorOrder::first, IntegratorOrder::second}) {
    GyroIntegrator integrator(order);
    double worst_step_drift = 0.0, worst_norm_error = 0.0;
    for (int k = 0; k < 1'000'000; ++k) {
      const double before = integrator.orientation().squaredNorm();
      const bool renormalized =
          integrator.step(Vector3d(rate(rng), rate(rng), rate(rng)), (k % 7 + 1) * 1e-3);
      const double after = integrator.orientation().squaredNorm();
      if (!renormalized) worst_step_drift = std::max(worst_step_drift, std::abs(after - before));
      worst_norm_error = std::max(worst_norm_error, std::abs(integrator.orientation().norm() - 1));
    }
    std::printf("worst |q|² change per step %.2e, worst | |q| - 1 | %.2e\n", worst_step_drift,
                worst_norm_error);
    EXPECT_LT(worst_step_drift, GyroIntegrator::kMaxSquaredNormDriftPerStep);
    EXPECT_LE(worst_norm_error, GyroIntegrator::kRenormalizeTolerance);
  }
}

TEST(GyroIntegrator, ResetForgetsTheConingHistory) {
  GyroIntegrator a(IntegratorOrder::second), b(IntegratorOrder::second);
  a.step(Vector3d(1, 0, 0), 0.01);
  a.reset(Quaterniond::Identity());
  a.step(Vector3d(0, 1, 0), 0.01);
  b.step(Vector3d(0, 1, 0), 0.01);
  EXPECT_EQ(a.orientation().coeffs(), b.orientation().coeffs());
}

}  // namespace
}  // namespace imutrack
