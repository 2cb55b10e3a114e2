// The test that keeps readings no IMU can report (a corrupted value, a bit flip) away from the
// tracker's state and from the calibration's figures. The bounds are TrackerParams'
// max_rate_rad_s, max_specific_force_m_s2 and max_field_uT.
#pragma once

#include <Eigen/Core>

namespace imutrack {

/// |v_i| ≤ bound on every axis; false for NaN (every comparison with it is false) and ±inf.
/// The norm is tested first: |v| ≤ bound implies every |v_i| ≤ bound, and it is the case of every
/// real reading, at half the instructions of three separate tests (which decide the rest).
[[gnu::always_inline]] inline bool within_range(const Eigen::Vector3d& v, double bound) {
  if (v.squaredNorm() <= bound * bound) [[likely]]
    return true;
  return (v.array().abs() <= bound).all();
}
}  // namespace imutrack
