// EstimateResampler (estimate_resampler.hpp), against orientations written down independently
// with Eigen's AngleAxis: between two estimates the body turns along the geodesic about its own
// axis (q_a ⊗ Rz(s·90°), not Rz(s·90°) ⊗ q_a), at constant rate; at a pushed time the estimate
// comes back unchanged; outside the span the answer is NaN and flagged.
#include "imutrack/tracker/estimate_resampler.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace imutrack {
namespace {

constexpr double kPi = std::numbers::pi;

Eigen::Quaterniond about(double angle_rad, const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle_rad, axis.normalized()));
}

double angle_between(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b);
}

// Tilted 60° about x, then a quarter turn about the body's z over one second.
struct QuarterTurn {
  Eigen::Quaterniond start = about(kPi / 3, Eigen::Vector3d::UnitX());
  Estimate a, b;
  QuarterTurn() {
    a.t_s = 10.0;
    a.q = start;
    b.t_s = 11.0;
    b.q = start * about(kPi / 2, Eigen::Vector3d::UnitZ());
    b.omega_rad_s = Eigen::Vector3d(0, 0, kPi / 2);
    b.status = 256;
  }
};

TEST(EstimateResampler, BetweenTwoEstimatesTheBodyTurnsAboutItsOwnAxisAtConstantRate) {
  const QuarterTurn turn;
  EstimateResampler r;
  r.push(turn.a);
  r.push(turn.b);
  for (const double s : {0.1, 0.25, 0.5, 0.9}) {
    const Estimate e = r.at(turn.a.t_s + s);
    const Eigen::Quaterniond body_frame = turn.start * about(s * kPi / 2, Eigen::Vector3d::UnitZ());
    const Eigen::Quaterniond world_frame =
        about(s * kPi / 2, Eigen::Vector3d::UnitZ()) * turn.start;
    EXPECT_LT(angle_between(e.q, body_frame), 1e-12) << s;
    EXPECT_GT(angle_between(e.q, world_frame), 0.1) << "the world-frame path is another one";
    EXPECT_NEAR(e.t_s, turn.a.t_s + s, 1e-12);
    EXPECT_EQ(e.omega_rad_s, turn.b.omega_rad_s) << "the rate of b was held over (t_a, t_b]";
    EXPECT_TRUE(e.status & kStatusInterpolated);
  }
}

TEST(EstimateResampler, APushedTimeGivesItsEstimateAndOutsideTheSpanIsNan) {
  const QuarterTurn turn;
  EstimateResampler r;
  EXPECT_TRUE(r.empty());
  r.push(turn.a);
  r.push(turn.b);
  const Estimate at_b = r.at(turn.b.t_s);
  EXPECT_EQ(at_b.q.coeffs(), turn.b.q.coeffs());
  EXPECT_FALSE(at_b.status & kStatusInterpolated);
  for (const double t : {turn.a.t_s - 0.5, turn.b.t_s + 0.5}) {
    const Estimate e = r.at(t);
    EXPECT_TRUE(std::isnan(e.q.w())) << t;
    EXPECT_TRUE(e.status & kStatusOutOfRange) << t;
  }
}

// q and −q are one rotation: an estimate whose sign flipped between samples still turns by the
// short way (a quarter turn, not three quarters).
TEST(EstimateResampler, ASignFlipBetweenEstimatesTakesTheShortWay) {
  QuarterTurn turn;
  turn.b.q.coeffs() = -turn.b.q.coeffs();
  EstimateResampler r;
  r.push(turn.a);
  r.push(turn.b);
  const Estimate mid = r.at(turn.a.t_s + 0.5);
  EXPECT_LT(angle_between(mid.q, turn.start * about(kPi / 4, Eigen::Vector3d::UnitZ())), 1e-12);
}

}  // namespace
}  // namespace imutrack
