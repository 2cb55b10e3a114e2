// The ROS 2 messages imutrack writes into MCAP files, in CDR (little-endian, encapsulation
// 0x0001), with their schemas as rosbag2 records them (ros2msg: the message's definition, then
// each type it uses after a line of 80 '='): what Foxglove, PlotJuggler and `ros2 bag` decode.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <string_view>

namespace imutrack::bags::ros2 {

inline constexpr std::string_view kQuaternionStamped = "geometry_msgs/msg/QuaternionStamped";
inline constexpr std::string_view kImu = "sensor_msgs/msg/Imu";
inline constexpr std::string_view kMagneticField = "sensor_msgs/msg/MagneticField";

/// The ros2msg schema text of one of the three types above.
std::string schema_text(std::string_view type);

/// std_msgs/Header's stamp and frame.
struct Header {
  std::int64_t stamp_ns = 0;  ///< ns since 1970
  std::string_view frame_id;
};

/// Each encodes its message into out (replaced; its capacity reused).
void encode_quaternion_stamped(const Header& header, const Eigen::Quaterniond& q, std::string& out);
/// An Imu message; a field not given has its covariance's first element -1 (REP 145), and
/// orientation_covariance is zeros ("unknown") when the orientation is given.
struct ImuFields {
  const Eigen::Quaterniond* orientation = nullptr;
  const Eigen::Vector3d* angular_velocity_rad_s = nullptr;
  const Eigen::Vector3d* linear_acceleration_m_s2 = nullptr;
};
void encode_imu(const Header& header, const ImuFields& fields, std::string& out);
void encode_magnetic_field(const Header& header, const Eigen::Vector3d& field_T, std::string& out);

}  // namespace imutrack::bags::ros2
