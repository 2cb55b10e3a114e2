#include "imutrack/bags/mcap_estimate_writer.hpp"

#include <cmath>

#include "imutrack/bags/ros2_messages.hpp"
#include "imutrack/version.hpp"

namespace imutrack::bags {

namespace {

std::uint16_t ros2_channel(McapWriter& mcap, std::string_view type, const char* topic) {
  const std::uint16_t schema = mcap.add_schema(type, "ros2msg", ros2::schema_text(type));
  return mcap.add_channel(schema, topic, "cdr");
}

}  // namespace

McapEstimateWriter::McapEstimateWriter(OutputFile out, std::int64_t utc_start_ns, Readings readings)
    : mcap_(std::move(out), {"ros2", std::string("imutrack ") + kVersion}),
      utc_start_ns_(utc_start_ns) {
  orientation_ = ros2_channel(mcap_, ros2::kQuaternionStamped, kOrientationTopic);
  imu_ = ros2_channel(mcap_, ros2::kImu, kImuTopic);
  if (readings == Readings::written) {
    readings_ = ros2_channel(mcap_, ros2::kImu, kReadingsTopic);
    mag_ = ros2_channel(mcap_, ros2::kMagneticField, kMagTopic);
  }
}

std::int64_t McapEstimateWriter::stamp_ns(double t_s) const {
  return utc_start_ns_ + std::llround(t_s * 1e9);
}

void McapEstimateWriter::write(const Estimate& e) {
  const std::int64_t t = stamp_ns(e.t_s);
  const auto log_time = static_cast<std::uint64_t>(t);
  ros2::encode_quaternion_stamped({t, "world"}, e.q, message_);
  mcap_.write(orientation_, log_time, log_time, message_);
  ros2::encode_imu({t, "imu"}, {&e.q, &e.omega_rad_s, nullptr}, message_);
  mcap_.write(imu_, log_time, log_time, message_);
}

void McapEstimateWriter::write_reading(const ImuSample& s) {
  const std::int64_t t = stamp_ns(s.t_s);
  const auto log_time = static_cast<std::uint64_t>(t);
  const Eigen::Vector3d* accel = s.accel_m_s2 ? &*s.accel_m_s2 : nullptr;
  ros2::encode_imu({t, "imu"}, {nullptr, &s.gyro_rad_s, accel}, message_);
  mcap_.write(readings_, log_time, log_time, message_);
  if (s.mag_uT) {
    ros2::encode_magnetic_field({t, "imu"}, *s.mag_uT * 1e-6, message_);  // µT → T
    mcap_.write(mag_, log_time, log_time, message_);
  }
}

}  // namespace imutrack::bags
