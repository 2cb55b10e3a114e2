// Initial orientation from the accelerometer: at rest it measures the specific force, +g along the
// world's up axis, so the tilt (roll and pitch) follows from its direction. Heading is unobservable
// from gravity alone and is set to yaw 0.
#pragma once

#include <Eigen/Geometry>
#include <optional>

namespace imutrack {

/// The orientation with yaw 0 that maps the measured specific force (body frame, any unit) onto
/// world +z (eq. 2.4). nullopt when the reading is not finite or too small to have a direction.
std::optional<Eigen::Quaterniond> orientation_from_gravity(const Eigen::Vector3d& accel_body);

}  // namespace imutrack
