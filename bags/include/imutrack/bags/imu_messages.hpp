// sensor_msgs' Imu and MagneticField, taken out of their serialized bytes: ROS 1's (packed
// little-endian) or ROS 2's CDR (a 4-byte encapsulation header, little- or big-endian, each
// number aligned to its size). The fields are in the messages' own units: rad/s, m/s², tesla.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string_view>

#include "imutrack/bags/topic_log.hpp"

namespace imutrack::bags {

/// The message types imutrack reads, by their ROS 1 and ROS 2 names.
enum class ImuMessageType : unsigned char { imu, magnetic_field, other };
ImuMessageType imu_message_type(std::string_view type_name);

/// std_msgs/Header's stamp, in ns since the epoch (0 when the publisher left it unset).
struct Stamp {
  std::int64_t ns = 0;
};

struct ImuMessage {
  Stamp stamp;
  /// As the message has it; REP 145: orientation_covariance[0] = -1 says there is none.
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  bool has_orientation = false;
  Eigen::Vector3d angular_velocity_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d linear_acceleration_m_s2 = Eigen::Vector3d::Zero();
  /// REP 145 again: linear_acceleration_covariance[0] = -1 says the device has no accelerometer.
  bool has_linear_acceleration = true;
};

struct MagneticFieldMessage {
  Stamp stamp;
  Eigen::Vector3d field_T = Eigen::Vector3d::Zero();
};

/// Decodes data serialized as encoding says. Throws CutRecord (byte_cursor.hpp) for a message
/// too short for its fields or a CDR encapsulation other than plain CDR.
void decode_imu(std::string_view data, MessageEncoding encoding, ImuMessage& out);
void decode_magnetic_field(std::string_view data, MessageEncoding encoding,
                           MagneticFieldMessage& out);

}  // namespace imutrack::bags
