// What the smoother's passes and stages share about a spooled sample: its bits, its flags, and
// the conversions between the spool's floats and the arithmetic's doubles.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "imutrack/tracker/estimate.hpp"

namespace imutrack::detail {

// SpooledSample::has: the readings it has; kForce and kField once the stages found them usable.
inline constexpr std::uint8_t kHasAccel = 1, kHasMag = 2, kForce = 4, kField = 8;

// A flag of the smoother's own, cleared before an estimate is handed out: both passes rejected
// the field here (the heading is held).
inline constexpr std::uint32_t kMagRejectedByBoth = 1u << 31;
static_assert((kMagRejectedByBoth & kStatusRejected) == 0);

inline bool refused(std::uint32_t status) {
  return (status & kStatusRejected) != 0;
}

// Samples whose rate was integrated over the interval before them (the others start the stream,
// follow a gap or a resume, or were refused).
inline bool integrated(std::uint32_t status) {
  return !(status & (kStatusRejected | kStatusFirstSample | kStatusGap | kStatusResumed));
}

// A reading as floats: beyond a float's range, the sign at its limit (still beyond any IMU's,
// so refused as the live tracker refuses it); NaN and infinities as they are.
inline std::array<float, 3> reading_to_float(const Eigen::Vector3d& v) {
  constexpr double kMax = std::numeric_limits<float>::max();
  if ((v.array().abs() <= kMax).all()) [[likely]] {
    return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
  }
  std::array<float, 3> f;
  for (int i = 0; i < 3; ++i) {
    const double x = v[i];
    f[i] = static_cast<float>(std::isfinite(x) && std::abs(x) > kMax ? std::copysign(kMax, x) : x);
  }
  return f;
}

// A value the passes computed (finite, and far within a float's range) as floats.
inline std::array<float, 3> to_float(const Eigen::Vector3d& v) {
  return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}

inline Eigen::Vector3d to_double(const std::array<float, 3>& f) {
  return {f[0], f[1], f[2]};
}

}  // namespace imutrack::detail
