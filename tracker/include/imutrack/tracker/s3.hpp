// Lie-group operations on the unit-quaternion sphere S³.
//
// Equation numbers refer to chapter 2 ("Preliminary") of the quaternion preliminaries the project
// follows (the chapter that defines eq. 2.1-2.11; docs/conventions.md summarises it):
//   * Hamilton quaternions, scalar first (w, x, y, z) in every file and message; Eigen::Quaternion
//     in code (whose coefficient *storage* is x, y, z, w: never index coeffs() by hand).
//   * A unit quaternion q maps body-frame vectors to the world frame: v_w = q v_b q⁻¹ (eq. 2.4).
//   * Two kinds of tangent vector, each with its own names:
//       exp(θ), log(q)            the rotation vector θ of manif and Sophus: exp(θ) rotates by |θ|
//                                 about θ̂. A body rate ω held for Δt is exp(ω Δt).
//       exp_half(v), log_half(q)  the half-angle vector v = θ/2 of eq. 2.7 and 2.8 themselves:
//                                 exp_half(v) = (cos|v|, v̂ sin|v|) rotates by 2|v|. The integrator
//                                 and the correction work in these (eq. 2.5: ω Δt / 2).
//     Rotation angles shown to users are 2·dist, in degrees.
//
// The names follow manif and Sophus: compose, inverse, exp, log, dist, slerp. Everything is a
// template on the scalar so that a float instantiation serves small targets; the tracker uses
// double.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <numbers>

namespace imutrack::s3 {

template <typename Scalar>
using Quaternion = Eigen::Quaternion<Scalar>;
template <typename Scalar>
using Vector3 = Eigen::Matrix<Scalar, 3, 1>;

namespace detail {
// exp() evaluates cos θ and sin θ / θ as polynomials in θ² below these |v|² (θ = |v|), with no sqrt
// and no libm call: the path every realistic sample takes. Each tier is exact to the scalar's
// rounding: the first term left out is θ⁸/8! ≈ 6e-19 at θ = 0.02 (double, tier 1),
// θ¹⁴/14! ≈ 4e-20 at θ = 0.25 (tier 2), θ⁸/8! ≈ 2.5e-12 at θ = 0.1 (float, tier 1).
// θ = |ω|Δt/2, so tier 1 holds up to 4 rad/s at 100 Hz and 40 rad/s at 1 kHz, tier 2 up to 50 rad/s
// at 100 Hz.
template <typename Scalar>
constexpr Scalar kExpShortSeriesMaxSquaredNorm = std::is_same_v<Scalar, float> ? Scalar(0.01)
                                                                               : Scalar(4e-4);
template <typename Scalar>
constexpr Scalar kExpSeriesMaxSquaredNorm = Scalar(0.0625);

// The rare large-angle case, kept out of line so that exp() itself stays small enough to inline
// into the integrator's loop (a call there costs more than the whole series).
template <typename Scalar>
[[gnu::noinline]] void cos_and_sinc_libm(Scalar t2, Scalar& cos_t, Scalar& sin_t_over_t) {
  const Scalar t = std::sqrt(t2);
  cos_t = std::cos(t);
  sin_t_over_t = std::sin(t) / t;
}
}  // namespace detail

/// q1 ⊗ q2, the Hamilton product (eq. 2.2, 2.3). Applies q2 first, then q1, to body vectors.
/// Written out with pairwise sums, which shortens the dependency chain when orientations are
/// composed one after another (the integrator's inner loop) compared with Eigen's operator*.
template <typename Scalar>
[[gnu::always_inline]] inline Quaternion<Scalar> compose(const Quaternion<Scalar>& q1,
                                                         const Quaternion<Scalar>& q2) {
  const Scalar w1 = q1.w(), x1 = q1.x(), y1 = q1.y(), z1 = q1.z();
  const Scalar w2 = q2.w(), x2 = q2.x(), y2 = q2.y(), z2 = q2.z();
  return Quaternion<Scalar>(
      (w1 * w2 - x1 * x2) - (y1 * y2 + z1 * z2), (w1 * x2 + x1 * w2) + (y1 * z2 - z1 * y2),
      (w1 * y2 - x1 * z2) + (y1 * w2 + z1 * x2), (w1 * z2 + x1 * y2) - (y1 * x2 - z1 * w2));
}

/// q⁻¹ = (w, −x, −y, −z) / |q|² (eq. 2.3 and the text below it); for unit q the conjugate.
template <typename Scalar>
Quaternion<Scalar> inverse(const Quaternion<Scalar>& q) {
  return q.inverse();
}

/// exp_half(v) = (cos|v|, v̂ sin|v|) (eq. 2.7) of a half-angle vector v: a unit quaternion rotating
/// by 2|v| about v̂. Exact to rounding for every v; small |v| use series in |v|² that avoid sqrt,
/// sin and cos.
template <typename Scalar>
[[gnu::always_inline]] inline Quaternion<Scalar> exp_half(const Vector3<Scalar>& v) {
  const Scalar t2 = v.squaredNorm();
  Scalar cos_t;
  Scalar sin_t_over_t;
  // Coefficients as constants (divisions would cost more than libm), grouped by Estrin's scheme:
  // the shorter dependency chain lets a stream of steps overlap in the CPU.
  if (t2 <= detail::kExpShortSeriesMaxSquaredNorm<Scalar>) {
    const Scalar t4 = t2 * t2;
    cos_t = (Scalar(1) - t2 * Scalar(1.0 / 2)) + t4 * (Scalar(1.0 / 24) - t2 * Scalar(1.0 / 720));
    sin_t_over_t =
        (Scalar(1) - t2 * Scalar(1.0 / 6)) + t4 * (Scalar(1.0 / 120) - t2 * Scalar(1.0 / 5040));
  } else if (t2 <= detail::kExpSeriesMaxSquaredNorm<Scalar>) {
    const Scalar t4 = t2 * t2;
    const Scalar t8 = t4 * t4;
    cos_t =
        ((Scalar(1) - t2 * Scalar(1.0 / 2)) + t4 * (Scalar(1.0 / 24) - t2 * Scalar(1.0 / 720))) +
        t8 * ((Scalar(1.0 / 40320) - t2 * Scalar(1.0 / 3628800)) + t4 * Scalar(1.0 / 479001600));
    sin_t_over_t =
        ((Scalar(1) - t2 * Scalar(1.0 / 6)) + t4 * (Scalar(1.0 / 120) - t2 * Scalar(1.0 / 5040))) +
        t8 * ((Scalar(1.0 / 362880) - t2 * Scalar(1.0 / 39916800)) + t4 * Scalar(1.0 / 6227020800));
  } else {
    detail::cos_and_sinc_libm(t2, cos_t, sin_t_over_t);
  }
  return Quaternion<Scalar>(cos_t, sin_t_over_t * v.x(), sin_t_over_t * v.y(),
                            sin_t_over_t * v.z());
}

/// log_half(q) (eq. 2.8): the half-angle vector v with exp_half(v) = ±q and |v| ≤ π/2, i.e. the
/// shortest of the two representatives q and −q of one rotation. Robust at w → 0 (|v| → π/2) and
/// at w → ±1 (v → 0, where atan(|v|/w)/|v| is replaced by its series). q must be of unit length.
template <typename Scalar>
Vector3<Scalar> log_half(const Quaternion<Scalar>& q) {
  // q and −q are one rotation (eq. 2.4); taking w ≥ 0 picks the shorter geodesic.
  const Scalar sign = q.w() < Scalar(0) ? Scalar(-1) : Scalar(1);
  const Scalar w = sign * q.w();
  const Vector3<Scalar> u = sign * q.vec();
  const Scalar n2 = u.squaredNorm();
  // For n = |u| ≪ w: atan(n/w)/n = (1/w)(1 − r/3 + r²/5 − r³/7), r = n²/w²; the first term left
  // out, r⁴/9, is below rounding when n² < sqrt(eps)-ish. Near w = 0 the general branch is exact.
  constexpr Scalar kSeriesMaxSquaredNorm =
      std::is_same_v<Scalar, float> ? Scalar(1e-4) : Scalar(1e-8);
  if (n2 < kSeriesMaxSquaredNorm) {
    const Scalar r = n2 / (w * w);
    return u * ((Scalar(1) - r * (Scalar(1) / 3 - r * (Scalar(1) / 5 - r / 7))) / w);
  }
  const Scalar n = std::sqrt(n2);
  return u * (std::atan2(n, w) / n);
}

/// exp(θ) of a rotation vector θ, as in manif and Sophus: the unit quaternion rotating by |θ|
/// about θ̂, exp_half(θ/2) (eq. 2.7). Halving is exact in floating point, so exp(ω Δt) and
/// exp_half(ω Δt / 2) are the same quaternion to the last bit.
template <typename Scalar>
[[gnu::always_inline]] inline Quaternion<Scalar> exp(const Vector3<Scalar>& theta) {
  return exp_half<Scalar>(Scalar(0.5) * theta);
}

/// log(q), the inverse of exp: the rotation vector θ of q with |θ| ≤ π, i.e. 2·log_half(q)
/// (eq. 2.8), the shorter of the two representatives q and −q. q must be of unit length.
template <typename Scalar>
Vector3<Scalar> log(const Quaternion<Scalar>& q) {
  return Scalar(2) * log_half<Scalar>(q);
}

/// Geodesic distance dist(q1, q2) = |log_half(q1⁻¹ q2)| (eq. 2.9), in [0, π/2]: half the angle of
/// the rotation between them. Bi-invariant (eq. 2.10). Computed as atan2(|v|, |w|) of the relative
/// quaternion, which is accurate for both tiny and near-antipodal differences.
template <typename Scalar>
Scalar dist(const Quaternion<Scalar>& q1, const Quaternion<Scalar>& q2) {
  const Quaternion<Scalar> d = q1.conjugate() * q2;
  return std::atan2(d.vec().norm(), std::abs(d.w()));
}

/// The angle of the rotation from q1 to q2, 2·dist (eq. 2.9), in radians, in [0, π].
template <typename Scalar>
Scalar rotation_angle(const Quaternion<Scalar>& q1, const Quaternion<Scalar>& q2) {
  return Scalar(2) * dist(q1, q2);
}

/// The angle of the rotation q itself, in radians, in [0, π].
template <typename Scalar>
Scalar rotation_angle(const Quaternion<Scalar>& q) {
  return Scalar(2) * std::atan2(q.vec().norm(), std::abs(q.w()));
}

/// slerp_t(q1, q2) = q1 exp_half(t · log_half(q1⁻¹ q2)) (eq. 2.11): constant angular velocity along
/// the shortest geodesic, slerp_0 = q1 and slerp_1 = ±q2 (the representative nearest q1).
template <typename Scalar>
Quaternion<Scalar> slerp(const Quaternion<Scalar>& q1, const Quaternion<Scalar>& q2, Scalar t) {
  return q1 * exp_half<Scalar>(t * log_half<Scalar>(q1.conjugate() * q2));
}

/// Rotates a body-frame vector into the world frame, v_w = q v_b q⁻¹ (eq. 2.4), for unit q.
/// Expanded as v + w t + u × t with t = 2 u × v (u = q's vector part), the same product Eigen's
/// operator* forms, but inlined: the drift correction rotates on its per-sample path.
template <typename Scalar>
[[gnu::always_inline]] inline Vector3<Scalar> rotate(const Quaternion<Scalar>& q,
                                                     const Vector3<Scalar>& v_body) {
  const Vector3<Scalar> u = q.vec();
  const Vector3<Scalar> t = Scalar(2) * u.cross(v_body);
  return v_body + q.w() * t + u.cross(t);
}

/// Renormalises q when its squared norm has drifted from 1 by more than 2·tolerance (|q| drifts by
/// about half as much as |q|²). Returns true if it did. Avoids a sqrt and a division per sample.
namespace detail {
template <typename Scalar>
[[gnu::noinline]] void renormalize(Quaternion<Scalar>& q, Scalar squared_norm) {
  q.coeffs() /= std::sqrt(squared_norm);
}
}  // namespace detail

/// The check is inlined and the rare renormalisation is not, so that in the integrator's loop q
/// stays in registers (a call would send it through memory on every step).
template <typename Scalar>
[[gnu::always_inline]] inline bool renormalize_if_drifted(Quaternion<Scalar>& q, Scalar tolerance) {
  const Scalar n2 = (q.w() * q.w() + q.x() * q.x()) + (q.y() * q.y() + q.z() * q.z());
  if (std::abs(n2 - Scalar(1)) <= Scalar(2) * tolerance) [[likely]] {
    return false;
  }
  detail::renormalize(q, n2);
  return true;
}

}  // namespace imutrack::s3
