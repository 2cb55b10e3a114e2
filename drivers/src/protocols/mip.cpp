#include "imutrack/drivers/protocols/mip.hpp"

#include <cstring>

#include "imutrack/drivers/protocols/big_endian.hpp"
#include "imutrack/tracker/s3.hpp"

namespace imutrack::mip {

namespace {

Eigen::Vector3d read_vector(const std::uint8_t* p) {
  return {wire::f32_be(p), wire::f32_be(p + 4), wire::f32_be(p + 8)};
}

}  // namespace

std::uint16_t fletcher16(const std::uint8_t* data, std::size_t n) {
  std::uint8_t a = 0, b = 0;
  for (std::size_t i = 0; i < n; ++i) {
    a = static_cast<std::uint8_t>(a + data[i]);
    b = static_cast<std::uint8_t>(b + a);
  }
  return static_cast<std::uint16_t>((a << 8) | b);
}

const std::uint8_t* Protocol::find_sync(const std::uint8_t* p, const std::uint8_t* end) {
  const void* found = std::memchr(p, kSync1, static_cast<std::size_t>(end - p));
  return found ? static_cast<const std::uint8_t*>(found) : end;
}

bool Protocol::checksum_ok(const std::uint8_t* frame, std::size_t n) {
  return fletcher16(frame, n - 2) == wire::u16_be(frame + n - 2);
}

FrameResult Protocol::decode(const std::uint8_t* frame, std::size_t n, double host_time_s,
                             DeviceSample& out) {
  if (frame[2] != kSensorDataSet) return FrameResult::unknown;
  const std::uint8_t* p = frame + 4;
  const std::uint8_t* const end = frame + n - 2;
  out.imu.t_s = host_time_s;
  out.imu.time_source = TimeSource::host;
  std::optional<Eigen::Vector3d> delta_theta;
  std::optional<double> delta_time_s;
  while (p < end) {
    const std::size_t length = p[0];  // includes the length and descriptor bytes
    if (length < 2 || static_cast<std::size_t>(end - p) < length) return FrameResult::malformed;
    const std::uint8_t descriptor = p[1];
    const std::uint8_t* value = p + 2;
    const std::size_t size = length - 2;
    p += length;
    switch (descriptor) {
      case kScaledAccel:
        if (size >= 12) out.imu.accel_m_s2 = read_vector(value) * kStandardGravity;
        break;
      case kScaledGyro:
        if (size >= 12) {
          out.imu.gyro_rad_s = read_vector(value);
          out.has_gyro = true;
        }
        break;
      case kScaledMag:
        if (size >= 12) out.imu.mag_uT = read_vector(value) * kMicroteslaPerGauss;
        break;
      case kDeltaTheta:
        if (size >= 12) {
          delta_theta = read_vector(value);
          out.delta_q = s3::exp_half<double>(*delta_theta * 0.5);
        }
        break;
      case kDeltaVelocity:
        if (size >= 12) out.delta_v_m_s = read_vector(value) * kStandardGravity;
        break;
      case kCompQuaternion:
        if (size >= 16) {
          out.orientation = Eigen::Quaterniond(wire::f32_be(value), wire::f32_be(value + 4),
                                               wire::f32_be(value + 8), wire::f32_be(value + 12));
        }
        break;
      case kReferenceTime:
        if (size >= 8) {
          const std::uint64_t ns = wire::u64_be(value);
          out.device_ticks = ns;
          out.imu.t_s = static_cast<double>(ns) * 1e-9;
          out.imu.time_source = TimeSource::device;
        }
        break;
      case kReferenceTimeDelta:
        if (size >= 8) delta_time_s = static_cast<double>(wire::u64_be(value)) * 1e-9;
        break;
      default:
        break;
    }
  }
  if (!out.has_gyro && delta_theta && delta_time_s && *delta_time_s > 0) {
    out.imu.gyro_rad_s = *delta_theta / *delta_time_s;
    out.has_gyro = true;
  }
  return FrameResult::sample;
}

}  // namespace imutrack::mip
