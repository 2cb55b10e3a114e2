// One IMU reading, in SI units, as every byte source, decoder and log reader delivers it.
#pragma once

#include <Eigen/Core>
#include <optional>

namespace imutrack {

/// Where a sample's timestamp came from: the device's own clock, or the host's monotonic clock at
/// the moment its bytes arrived (for protocols without a clock).
enum class TimeSource : unsigned char { device, host };

struct ImuSample {
  double t_s = 0.0;  ///< sample time, seconds; strictly increasing along a stream
  /// body-frame angular rate ω, rad/s, held over (t_prev, t]
  Eigen::Vector3d gyro_rad_s = Eigen::Vector3d::Zero();
  std::optional<Eigen::Vector3d>
      accel_m_s2;                         ///< specific force, m/s² (≈ +g on the up axis at rest)
  std::optional<Eigen::Vector3d> mag_uT;  ///< magnetic field, µT
  TimeSource time_source = TimeSource::device;
};

}  // namespace imutrack
