// LORD / HBK MicroStrain MIP (3DM-GX3/GX4/GX5, CV5/CX5, GQ7 ...).
//
//   0x75 0x65 DESC_SET PAYLOAD_LEN FIELDS CK_A CK_B,  field = LEN (incl. itself) | DESC | DATA
//
// The checksum is an 8-bit Fletcher over 0x75 .. the last payload byte, and everything is
// big-endian. Only the IMU data set 0x80 becomes samples: 0x04 scaled accel (g → m/s²), 0x05 scaled
// gyro (rad/s), 0x06 scaled mag (Gauss → µT), 0x07 delta theta (rad), 0x08 delta velocity
// (g·s → m/s), 0x0A complementary-filter quaternion. Time comes from the shared field 0xD5, the
// reference time in ns since the device started. Without 0x05 the rate is taken as Δθ / Δt from
// 0x07 and 0xD6 (reference time delta, ns). Other sets (command replies, GNSS, filter) count as
// unknown messages.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "imutrack/drivers/protocols/frame_decoder.hpp"

namespace imutrack::mip {

inline constexpr std::uint8_t kSync1 = 0x75;
inline constexpr std::uint8_t kSync2 = 0x65;
inline constexpr std::uint8_t kSensorDataSet = 0x80;
/// Standard gravity, m/s² per g: MIP's accelerations are in g.
inline constexpr double kStandardGravity = 9.80665;
inline constexpr double kMicroteslaPerGauss = 100.0;

enum SensorField : std::uint8_t {
  kScaledAccel = 0x04,
  kScaledGyro = 0x05,
  kScaledMag = 0x06,
  kDeltaTheta = 0x07,
  kDeltaVelocity = 0x08,
  kCompQuaternion = 0x0A,
  kReferenceTime = 0xD5,
  kReferenceTimeDelta = 0xD6,
};

/// The two Fletcher sums (a in the high byte, b in the low) of n bytes.
std::uint16_t fletcher16(const std::uint8_t* data, std::size_t n);

struct Protocol {
  static constexpr std::string_view kName = "mip";
  static constexpr bool kGapsAreSeparators = false;
  static constexpr std::size_t kMaxFrameBytes = 4 + 255 + 2;
  static const std::uint8_t* find_sync(const std::uint8_t* p, const std::uint8_t* end);
  FrameLength frame_length(const std::uint8_t* p, std::size_t available) const {
    if (available < 2) return FrameLength::more();
    if (p[1] != kSync2) return FrameLength::no_sync();
    if (available < 4) return FrameLength::more();
    return FrameLength::of(4 + std::size_t{p[3]} + 2, available);  // at most 261: no cap needed
  }
  static bool checksum_ok(const std::uint8_t* frame, std::size_t n);
  FrameResult decode(const std::uint8_t* frame, std::size_t n, double host_time_s,
                     DeviceSample& out);
};

using Decoder = FrameDecoder<Protocol>;

}  // namespace imutrack::mip
