// Property tests of the S³ operations, run alike for double and float (as manif and Sophus test
// every group with the same properties).
#include "imutrack/tracker/s3.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "imutrack/tracker/euler_angles.hpp"

namespace imutrack {
namespace {

template <typename Scalar>
using Q = s3::Quaternion<Scalar>;
template <typename Scalar>
using V = s3::Vector3<Scalar>;

template <typename Scalar>
struct Tolerance;
template <>
struct Tolerance<double> {
  static constexpr double value = 1e-12;
};
template <>
struct Tolerance<float> {
  static constexpr float value = 2e-5f;
};

template <typename Scalar>
class S3Properties : public ::testing::Test {
 protected:
  static constexpr Scalar tol = Tolerance<Scalar>::value;

  Q<Scalar> random_unit() {
    std::normal_distribution<double> n;
    Eigen::Quaterniond q(n(rng_), n(rng_), n(rng_), n(rng_));
    return q.normalized().cast<Scalar>();
  }
  V<Scalar> random_vector(double max_norm) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Eigen::Vector3d v(u(rng_), u(rng_), u(rng_));
    std::uniform_real_distribution<double> len(0.0, max_norm);
    return (v.normalized() * len(rng_)).cast<Scalar>();
  }
  // q and −q are one rotation (eq. 2.4): compare up to sign.
  static Scalar rotation_gap(const Q<Scalar>& a, const Q<Scalar>& b) {
    return std::min((a.coeffs() - b.coeffs()).norm(), (a.coeffs() + b.coeffs()).norm());
  }

  std::mt19937 rng_{20261212};
};

using Scalars = ::testing::Types<double, float>;
TYPED_TEST_SUITE(S3Properties, Scalars);

TYPED_TEST(S3Properties, ExpIsClosedFormAndUnit) {
  using Scalar = TypeParam;
  for (int i = 0; i < 1000; ++i) {
    // Across the series/closed-form boundary and up to |v| = π.
    const auto v = this->random_vector(i % 2 ? 0.4 : 3.1);
    const auto q = s3::exp_half<Scalar>(v);
    const Scalar n = v.norm();
    EXPECT_NEAR(q.norm(), Scalar(1), this->tol);
    EXPECT_NEAR(q.w(), std::cos(n), this->tol);
    if (n > 0) {
      EXPECT_LT((q.vec() - v / n * std::sin(n)).norm(), this->tol);
    }
  }
}

TYPED_TEST(S3Properties, ExpSeriesMatchesLibmAtItsBoundary) {
  using Scalar = TypeParam;
  const Scalar edge1 = std::sqrt(s3::detail::kExpShortSeriesMaxSquaredNorm<Scalar>);
  const Scalar edge2 = std::sqrt(s3::detail::kExpSeriesMaxSquaredNorm<Scalar>);
  for (Scalar n : {edge1 * Scalar(0.999), edge1, edge1 * Scalar(1.001), edge2 * Scalar(0.999),
                   edge2, edge2 * Scalar(1.001), Scalar(1e-8), Scalar(0)}) {
    const V<Scalar> v(n, 0, 0);
    const auto q = s3::exp_half<Scalar>(v);
    EXPECT_NEAR(q.w(), std::cos(n), std::numeric_limits<Scalar>::epsilon() * 2);
    EXPECT_NEAR(q.x(), std::sin(n), std::numeric_limits<Scalar>::epsilon() * 2);
  }
}

TYPED_TEST(S3Properties, LogInvertsExpInsideTheInjectivityBall) {
  using Scalar = TypeParam;
  for (int i = 0; i < 1000; ++i) {
    const auto v = this->random_vector(std::numbers::pi / 2 * 0.999);
    EXPECT_LT((s3::log_half<Scalar>(s3::exp_half<Scalar>(v)) - v).norm(), this->tol * 10)
        << v.transpose();
  }
}

TYPED_TEST(S3Properties, ExpInvertsLogOnRandomRotations) {
  using Scalar = TypeParam;
  for (int i = 0; i < 1000; ++i) {
    const auto q = this->random_unit();
    const auto v = s3::log_half<Scalar>(q);
    EXPECT_LE(v.norm(), Scalar(std::numbers::pi / 2) + this->tol);
    EXPECT_LT(this->rotation_gap(s3::exp_half<Scalar>(v), q), this->tol * 10);
  }
}

// The rotation-vector pair of manif and Sophus: exp(θ) is the rotation by |θ| (not 2|θ|) about θ̂,
// as Eigen's AngleAxis writes it down independently, and log inverts it for |θ| < π.
TYPED_TEST(S3Properties, ExpOfARotationVectorRotatesByItsLength) {
  using Scalar = TypeParam;
  for (int i = 0; i < 1000; ++i) {
    const auto theta = this->random_vector(std::numbers::pi * 0.999);
    const auto q = s3::exp<Scalar>(theta);
    EXPECT_NEAR(s3::rotation_angle(q), theta.norm(), this->tol * 10);
    const Eigen::Quaternion<Scalar> axis_angle(
        Eigen::AngleAxis<Scalar>(theta.norm(), theta.normalized()));
    EXPECT_LT(this->rotation_gap(q, axis_angle), this->tol * 10) << theta.transpose();
    EXPECT_LT((s3::log<Scalar>(q) - theta).norm(), this->tol * 20) << theta.transpose();
  }
  // A quarter turn about z takes x to y.
  const V<Scalar> x_axis(1, 0, 0);
  const auto quarter = s3::exp<Scalar>(V<Scalar>(0, 0, Scalar(std::numbers::pi / 2)));
  EXPECT_LT((s3::rotate(quarter, x_axis) - V<Scalar>(0, 1, 0)).norm(), this->tol * 10);
}

TYPED_TEST(S3Properties, LogReturnsTheShortestRepresentative) {
  using Scalar = TypeParam;
  // exp(v) with π/2 < |v| < π is the same rotation as exp(v − π v̂); log must give the latter.
  for (int i = 0; i < 200; ++i) {
    auto v = this->random_vector(1.0);
    if (v.norm() < Scalar(0.05)) continue;
    const V<Scalar> axis = v.normalized();
    const Scalar long_angle = Scalar(std::numbers::pi / 2) + v.norm();
    const auto q = s3::exp_half<Scalar>(axis * long_angle);
    EXPECT_LT(q.w(), Scalar(0));
    const auto expected = axis * (long_angle - Scalar(std::numbers::pi));
    EXPECT_LT((s3::log_half<Scalar>(q) - expected).norm(), this->tol * 10);
    EXPECT_LT((s3::log_half<Scalar>(Q<Scalar>(-q.coeffs())) - expected).norm(), this->tol * 10);
  }
}

TYPED_TEST(S3Properties, LogIsRobustAtTheSingularPoints) {
  using Scalar = TypeParam;
  const Scalar tiny = std::numeric_limits<Scalar>::epsilon();
  // w → 1 and w → −1: the identity and its antipode, and rotations a rounding away from them.
  for (Scalar sign : {Scalar(1), Scalar(-1)}) {
    EXPECT_EQ(s3::log_half<Scalar>(Q<Scalar>(sign, 0, 0, 0)).norm(), Scalar(0));
    const Q<Scalar> near(sign * std::sqrt(Scalar(1) - tiny * tiny), tiny, 0, 0);
    const auto v = s3::log_half<Scalar>(near);
    EXPECT_TRUE(v.allFinite());
    EXPECT_NEAR(v.x(), sign * tiny, tiny * Scalar(1e-3));
  }
  // w → 0: half angle π/2 from either side, the π/2 v of eq. 2.8 in the limit.
  for (Scalar w : {Scalar(0), tiny, -tiny}) {
    const Q<Scalar> q(w, 0, std::sqrt(Scalar(1) - w * w), 0);
    const auto v = s3::log_half<Scalar>(q);
    EXPECT_NEAR(std::abs(v.y()), Scalar(std::numbers::pi / 2), this->tol);
    EXPECT_NEAR(v.x(), Scalar(0), this->tol);
  }
}

TYPED_TEST(S3Properties, DistIsBiInvariantAndSymmetric) {
  using Scalar = TypeParam;
  for (int i = 0; i < 1000; ++i) {
    const auto q1 = this->random_unit(), q2 = this->random_unit();
    const auto a = this->random_unit(), b = this->random_unit();
    const Scalar d = s3::dist(q1, q2);
    EXPECT_GE(d, Scalar(0));
    EXPECT_LE(d, Scalar(std::numbers::pi / 2) + this->tol);
    EXPECT_NEAR(d, s3::dist(q2, q1), this->tol * 10);
    EXPECT_NEAR(d, s3::dist<Scalar>(a * q1, a * q2), this->tol * 10);  // eq. 2.10, left
    EXPECT_NEAR(d, s3::dist<Scalar>(q1 * b, q2 * b), this->tol * 10);  // eq. 2.10, right
    EXPECT_NEAR(d, s3::log_half<Scalar>(s3::inverse(q1) * q2).norm(), this->tol * 10);  // eq. 2.9
    EXPECT_NEAR(s3::dist<Scalar>(q1, Q<Scalar>(-q1.coeffs())), Scalar(0), this->tol);
  }
}

TYPED_TEST(S3Properties, RotationAngleIsTwiceDist) {
  using Scalar = TypeParam;
  // A quarter turn about z: 90° between the two orientations, dist = π/4.
  const auto q = s3::exp_half<Scalar>(V<Scalar>(0, 0, Scalar(std::numbers::pi / 4)));
  EXPECT_NEAR(s3::rotation_angle<Scalar>(s3::Quaternion<Scalar>::Identity(), q),
              Scalar(std::numbers::pi / 2), this->tol);
  EXPECT_NEAR(s3::rotation_angle<Scalar>(q), Scalar(std::numbers::pi / 2), this->tol);
  // and it really is a quarter turn: x goes to y (eq. 2.4).
  EXPECT_LT((s3::rotate<Scalar>(q, V<Scalar>::UnitX()) - V<Scalar>::UnitY()).norm(), this->tol);
}

TYPED_TEST(S3Properties, SlerpHitsEndPointsAtConstantAngularVelocity) {
  using Scalar = TypeParam;
  for (int i = 0; i < 200; ++i) {
    const auto q1 = this->random_unit(), q2 = this->random_unit();
    EXPECT_LT(this->rotation_gap(s3::slerp<Scalar>(q1, q2, 0), q1), this->tol);
    EXPECT_LT(this->rotation_gap(s3::slerp<Scalar>(q1, q2, 1), q2), this->tol * 10);
    const Scalar total = s3::dist(q1, q2);
    // Equal steps in t are equal steps along the geodesic, and they add up.
    const auto a = s3::slerp<Scalar>(q1, q2, Scalar(0.25));
    const auto b = s3::slerp<Scalar>(q1, q2, Scalar(0.5));
    const auto c = s3::slerp<Scalar>(q1, q2, Scalar(0.75));
    EXPECT_NEAR(s3::dist(q1, a), total / 4, this->tol * 10);
    EXPECT_NEAR(s3::dist(a, b), total / 4, this->tol * 10);
    EXPECT_NEAR(s3::dist(b, c), total / 4, this->tol * 10);
    EXPECT_NEAR(s3::dist(q1, b) + s3::dist(b, q2), total, this->tol * 10);
  }
}

TYPED_TEST(S3Properties, ComposeAndInverseAreAGroup) {
  using Scalar = TypeParam;
  for (int i = 0; i < 200; ++i) {
    const auto a = this->random_unit(), b = this->random_unit(), c = this->random_unit();
    EXPECT_LT(
        this->rotation_gap(s3::compose(s3::compose(a, b), c), s3::compose(a, s3::compose(b, c))),
        this->tol);
    EXPECT_LT(this->rotation_gap(s3::compose(a, s3::inverse(a)), Q<Scalar>::Identity()), this->tol);
    // Hamilton, not JPL: i ⊗ j = k (eq. 2.1).
    EXPECT_LT(this->rotation_gap(s3::compose(Q<Scalar>(0, 1, 0, 0), Q<Scalar>(0, 0, 1, 0)),
                                 Q<Scalar>(0, 0, 0, 1)),
              this->tol);
    EXPECT_NEAR(s3::compose(Q<Scalar>(0, 1, 0, 0), Q<Scalar>(0, 0, 1, 0)).z(), Scalar(1),
                this->tol);
  }
}

TYPED_TEST(S3Properties, RenormalizesOnlyPastTheTolerance) {
  using Scalar = TypeParam;
  Q<Scalar> q(1, 0, 0, 0);
  q.coeffs() *= Scalar(1) + Scalar(1e-7);
  EXPECT_FALSE(s3::renormalize_if_drifted(q, Scalar(1e-6)));
  EXPECT_TRUE(s3::renormalize_if_drifted(q, Scalar(1e-8)));
  EXPECT_NEAR(q.norm(), Scalar(1), std::numeric_limits<Scalar>::epsilon() * 2);
}

TEST(EulerAngles, RoundTripAwayFromGimbalLock) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-3.1, 3.1), pitch(-1.5, 1.5);
  for (int i = 0; i < 500; ++i) {
    const EulerAngles<double> e{angle(rng), pitch(rng), angle(rng)};
    const auto back = euler_angles_zyx(quaternion_from_euler_zyx(e));
    EXPECT_NEAR(back.roll_rad, e.roll_rad, 1e-9);
    EXPECT_NEAR(back.pitch_rad, e.pitch_rad, 1e-9);
    EXPECT_NEAR(back.yaw_rad, e.yaw_rad, 1e-9);
  }
  // Yaw is about world z: a pure yaw of 30° turns body x 30° towards world y.
  const auto q = quaternion_from_euler_zyx<double>({0, 0, std::numbers::pi / 6});
  EXPECT_NEAR((q * Eigen::Vector3d::UnitX()).y(), 0.5, 1e-12);
}

}  // namespace
}  // namespace imutrack
