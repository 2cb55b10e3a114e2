// imutrack's estimates (and, for a recording, the readings they came from) as ROS 2 messages in
// an MCAP file, stamped with absolute times: the recording's UTC start plus t.
//   /imutrack/orientation  geometry_msgs/msg/QuaternionStamped, frame "world" (q body → world)
//   /imutrack/imu          sensor_msgs/msg/Imu, frame "imu": the orientation and the bias-
//                          corrected rate (orientation_covariance zeros: unknown, REP 145)
//   /imu/data, /imu/mag    with readings: the input's sensor_msgs/msg/Imu and MagneticField
#pragma once

#include <cstdint>
#include <string>

#include "imutrack/bags/mcap_writer.hpp"
#include "imutrack/tracker/estimate.hpp"
#include "imutrack/tracker/imu_sample.hpp"

namespace imutrack::bags {

class McapEstimateWriter {
 public:
  static constexpr const char* kOrientationTopic = "/imutrack/orientation";
  static constexpr const char* kImuTopic = "/imutrack/imu";
  static constexpr const char* kReadingsTopic = "/imu/data";
  static constexpr const char* kMagTopic = "/imu/mag";

  enum class Readings : bool { left_out, written };

  McapEstimateWriter(OutputFile out, std::int64_t utc_start_ns, Readings readings);

  void write(const Estimate& e);
  /// An input reading (Readings::written only).
  void write_reading(const ImuSample& s);
  /// The messages so far onto the disk (a chunk of their own).
  void flush() { mcap_.flush(); }
  /// Completes the file (summary, footer) and commits it.
  void close() { mcap_.close(); }

  const std::string& path() const { return mcap_.path(); }

 private:
  std::int64_t stamp_ns(double t_s) const;

  McapWriter mcap_;
  std::int64_t utc_start_ns_;
  std::uint16_t orientation_ = 0, imu_ = 0, readings_ = 0, mag_ = 0;
  std::string message_;
};

}  // namespace imutrack::bags
