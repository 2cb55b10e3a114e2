// What a protocol decoder delivers: the IMU sample in SI units, plus what the device said about it
// that the tracker does not need but users and tests do (its counters, its own clock, its own
// integrated increments and orientation).
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <optional>

#include "imutrack/tracker/imu_sample.hpp"

namespace imutrack {

struct DeviceSample {
  /// Time (device clock when the protocol has one, else host receive time: imu.time_source says
  /// which), gyro, and accel/mag when the frame had them. Meaningful only when has_gyro.
  ImuSample imu;
  bool has_gyro = false;  ///< the frame carried an angular rate (frames without one still count)
  /// Where the frame began in the decoder's byte stream: how many bytes had been fed to the
  /// decoder before its first one. With Decoder::bytes_fed() after a feed, the bytes the line
  /// carried from the frame's start to the end of the chunk (ClocklessTiming times by them).
  std::uint64_t frame_offset = 0;

  std::optional<std::uint64_t> packet_counter;  ///< device packet counter, wraps unrolled
  std::optional<std::uint64_t> device_ticks;    ///< device clock in its own ticks, wraps unrolled
  /// Orientation increment the device integrated over its output interval (Xsens DeltaQ; MIP
  /// delta theta as exp(Δθ/2)), body frame.
  std::optional<Eigen::Quaterniond> delta_q;
  std::optional<Eigen::Vector3d> delta_v_m_s;     ///< velocity increment, m/s
  std::optional<Eigen::Quaterniond> orientation;  ///< the device's own estimate, if it sent one
};

/// Receives decoded samples. Called from inside Decoder::feed(), once per measurement frame.
class SampleSink {
 public:
  virtual ~SampleSink() = default;
  virtual void on_sample(const DeviceSample& sample) = 0;
};

}  // namespace imutrack
