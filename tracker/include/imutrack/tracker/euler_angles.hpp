// Roll, pitch and yaw, for display only: the tracker's state is the quaternion, and Euler angles
// are singular at pitch ±90°. Z-Y-X (yaw about world z, then pitch about y, then roll about x), so
// that q = Rz(yaw) ⊗ Ry(pitch) ⊗ Rx(roll) maps body vectors to the world frame (eq. 2.4).
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace imutrack {

template <typename Scalar>
struct EulerAngles {
  Scalar roll_rad;   ///< about body x, in (−π, π]
  Scalar pitch_rad;  ///< about y, in [−π/2, π/2]
  Scalar yaw_rad;    ///< about world z, in (−π, π]
};

template <typename Scalar>
EulerAngles<Scalar> euler_angles_zyx(const Eigen::Quaternion<Scalar>& q) {
  const Scalar w = q.w(), x = q.x(), y = q.y(), z = q.z();
  const Scalar sin_pitch = std::clamp(Scalar(2) * (w * y - z * x), Scalar(-1), Scalar(1));
  return {std::atan2(Scalar(2) * (w * x + y * z), Scalar(1) - Scalar(2) * (x * x + y * y)),
          std::asin(sin_pitch),
          std::atan2(Scalar(2) * (w * z + x * y), Scalar(1) - Scalar(2) * (y * y + z * z))};
}

template <typename Scalar>
Eigen::Quaternion<Scalar> quaternion_from_euler_zyx(const EulerAngles<Scalar>& e) {
  using Axis = Eigen::AngleAxis<Scalar>;
  using V = Eigen::Matrix<Scalar, 3, 1>;
  return Eigen::Quaternion<Scalar>(Axis(e.yaw_rad, V::UnitZ()) * Axis(e.pitch_rad, V::UnitY()) *
                                   Axis(e.roll_rad, V::UnitX()));
}

}  // namespace imutrack
