// Fast forms of atan2 and exp for the small angles the drift correction almost always meets.
#pragma once

#include <Eigen/Geometry>
#include <cmath>

#include "imutrack/tracker/s3.hpp"

namespace imutrack::detail {

// atan2 with a series for the small angles the heading and inclination errors almost always are
// (|y| ≤ x/4: the first term left out, t¹¹/11, is below 1e-7 rad), libm (a hundred instructions,
// a tenth of the correction) otherwise.
inline double small_angle_atan2(double y, double x) {
  if (x > 0 && std::abs(y) <= 0.25 * x) [[likely]] {
    const double t = y / x, t2 = t * t;
    return t * (1 + t2 * (-1.0 / 3 + t2 * (1.0 / 5 + t2 * (-1.0 / 7 + t2 * (1.0 / 9)))));
  }
  return std::atan2(y, x);
}

// exp(v) (eq. 2.7) for the corrections' half-angle vectors, tens of micro-radians once converged:
// below |v|² = 1e-8 the first terms left out of cos and sin/θ, θ⁴/24 and θ⁴/120, are under half
// an ulp of 1, so two terms are exact to rounding.
[[gnu::always_inline]] inline Eigen::Quaterniond small_rotation(const Eigen::Vector3d& v) {
  const double t2 = v.squaredNorm();
  if (t2 < 1e-8) [[likely]] {
    const double sinc = 1 - t2 * (1.0 / 6);
    return Eigen::Quaterniond(1 - t2 * 0.5, sinc * v.x(), sinc * v.y(), sinc * v.z());
  }
  return s3::exp_half<double>(v);
}

}  // namespace imutrack::detail
