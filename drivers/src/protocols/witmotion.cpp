#include "imutrack/drivers/protocols/witmotion.hpp"

#include <cstring>
#include <numbers>

#include "imutrack/drivers/protocols/little_endian.hpp"
#include "imutrack/tracker/euler_angles.hpp"

namespace imutrack::witmotion {

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

double scaled(const std::uint8_t* p, double full_scale) {
  return wire::i16_le(p) / 32768.0 * full_scale;
}
Eigen::Vector3d triplet(const std::uint8_t* p, double full_scale) {
  return {scaled(p, full_scale), scaled(p + 2, full_scale), scaled(p + 4, full_scale)};
}
Eigen::Quaterniond from_angles(const std::uint8_t* p) {
  const Eigen::Vector3d rpy = triplet(p, kAngleFullScaleDeg) * kDegToRad;
  return quaternion_from_euler_zyx<double>({rpy.x(), rpy.y(), rpy.z()});
}
bool is_header(const std::uint8_t* p) {
  return p[0] == kHeader && p[1] == kCombined;
}

}  // namespace

const std::uint8_t* Protocol::find_sync(const std::uint8_t* p, const std::uint8_t* end) {
  const void* found = std::memchr(p, kHeader, static_cast<std::size_t>(end - p));
  return found ? static_cast<const std::uint8_t*>(found) : end;
}

FrameLength Protocol::frame_length(const std::uint8_t* p, std::size_t available) const {
  if (available < 2) return FrameLength::more();
  const std::uint8_t type = p[1];
  if (type >= 0x50 && type <= 0x5F) return FrameLength::of(11, available);
  if (type == kRegisterReply) return FrameLength::of(20, available);
  if (type != kCombined) return FrameLength::no_sync();
  if (available < 20) return FrameLength::more();
  bool header_inside = false;
  for (std::size_t i = 2; i + 1 < 20; ++i) header_inside = header_inside || is_header(p + i);
  if (!header_inside) return FrameLength::of(20, available);
  if (available < 22) return FrameLength::more();
  return is_header(p + 20) ? FrameLength::of(20, available) : FrameLength::bad();
}

bool Protocol::checksum_ok(const std::uint8_t* frame, std::size_t n) {
  if (n == 20) return true;  // 0x61 frames have no checksum
  unsigned sum = 0;
  for (std::size_t i = 0; i < 10; ++i) sum += frame[i];
  return (sum & 0xFF) == frame[10];
}

FrameResult Protocol::decode(const std::uint8_t* frame, std::size_t n, double host_time_s,
                             DeviceSample& out) {
  if (frame[1] == kRegisterReply) return FrameResult::unknown;  // a reply to a register read
  if (n == 20) {
    out.imu.t_s = host_time_s;
    out.imu.time_source = TimeSource::host;
    out.imu.accel_m_s2 = triplet(frame + 2, kAccelFullScaleG) * kStandardGravity;
    out.imu.gyro_rad_s = triplet(frame + 8, kGyroFullScaleDegS) * kDegToRad;
    out.has_gyro = true;
    out.orientation = from_angles(frame + 14);
    out.frame_offset = frame_offset_;
    return FrameResult::sample;
  }
  const std::uint8_t type = frame[1];
  FrameResult result = FrameResult::no_sample;
  // The types starting over means the previous cycle is complete (a frame of it may be lost).
  if (group_has_data_ && type <= previous_type_) {
    if (cycle_last_type_ == 0) cycle_last_type_ = highest_type_;
    out = group_;
    result = FrameResult::sample;
    start_cycle();
  }
  previous_type_ = type;
  if (type > highest_type_) highest_type_ = type;
  const std::uint8_t* d = frame + 2;
  switch (type) {
    case kAccel:
      group_.imu.accel_m_s2 = triplet(d, kAccelFullScaleG) * kStandardGravity;
      break;
    case kGyro:
      group_.imu.gyro_rad_s = triplet(d, kGyroFullScaleDegS) * kDegToRad;
      group_.has_gyro = true;
      break;
    case kAngle:
      if (!group_.orientation) group_.orientation = from_angles(d);
      break;
    case kQuaternion:
      group_.orientation = Eigen::Quaterniond(scaled(d, 1.0), scaled(d + 2, 1.0),
                                              scaled(d + 4, 1.0), scaled(d + 6, 1.0));
      break;
    case kMag:
      // Raw counts: the unit differs between models and is not in the frame (kMagUnit).
      group_.imu.mag_uT =
          Eigen::Vector3d(wire::i16_le(d), wire::i16_le(d + 2), wire::i16_le(d + 4));
      break;
    default:
      break;  // time, pressure, GPS: not used
  }
  if (!group_has_data_) group_.frame_offset = frame_offset_;
  group_has_data_ = true;
  group_.imu.t_s = host_time_s;
  group_.imu.time_source = TimeSource::host;
  // Emit at the learned end of a cycle; if a sample for the previous cycle goes out now, this
  // one follows it through take_completed.
  if (type == cycle_last_type_) {
    if (result == FrameResult::sample) {
      group_complete_ = true;
    } else {
      out = group_;
      result = FrameResult::sample;
      start_cycle();
    }
  }
  return result;
}

bool Protocol::take_completed(DeviceSample& out) {
  if (!group_complete_) return false;
  out = group_;
  start_cycle();
  return true;
}

void Protocol::start_cycle() {
  group_ = DeviceSample{};
  group_has_data_ = false;
  group_complete_ = false;
  highest_type_ = 0;
  previous_type_ = 0;
}

}  // namespace imutrack::witmotion
