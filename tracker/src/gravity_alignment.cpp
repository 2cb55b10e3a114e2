#include "imutrack/tracker/gravity_alignment.hpp"

#include <cmath>

#include "imutrack/tracker/euler_angles.hpp"

namespace imutrack {

std::optional<Eigen::Quaterniond> orientation_from_gravity(const Eigen::Vector3d& accel_body) {
  // Too short to have a reliable direction: below 1e-6 of any plausible unit of g.
  constexpr double kMinNorm = 1e-9;
  if (!accel_body.allFinite() || accel_body.norm() < kMinNorm) return std::nullopt;
  // With q = Rz(0) Ry(pitch) Rx(roll), world up seen in the body is
  // (−sin pitch, sin roll cos pitch, cos roll cos pitch), the direction the accelerometer measures.
  const double roll = std::atan2(accel_body.y(), accel_body.z());
  const double pitch = std::atan2(-accel_body.x(), std::hypot(accel_body.y(), accel_body.z()));
  return quaternion_from_euler_zyx<double>({roll, pitch, 0.0});
}

}  // namespace imutrack
