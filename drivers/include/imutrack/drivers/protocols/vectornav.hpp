// VectorNav VN-100/200/300 serial output, binary and ASCII (both may share one port).
//
// Binary: 0xFA | groups (u8) | one u16 LE field mask per group | fields (LE) | CRC-16 (BE).
// CRC-16/XMODEM runs over everything after 0xFA, and over the CRC too it gives 0. Field sizes are
// fixed per (group, bit). Groups 1 (common) and 3 (IMU) are supported; a frame selecting other
// groups, or using extension bits, cannot be sized and is refused. To the sample: TimeStartup (ns,
// device clock), AngularRate (rad/s), Accel (m/s²), MagPres (Gauss → µT), Quaternion (x,y,z,w on
// the wire).
//
// ASCII: "$VNxxx,f1,...,fn*CK\r\n". CK is an 8-bit XOR (2 hex digits) or a CRC-16 (4 hex digits)
// of the bytes between '$' and '*'. $VNYMR (yaw, pitch, roll, mag G, accel, gyro), $VNIMU (mag,
// accel, gyro, temp, pressure) and $VNQMR (quaternion x,y,z,w, mag, accel, gyro) become samples,
// timed on arrival (ASCII output carries no device time). Register replies and errors count as
// unknown messages.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "imutrack/drivers/protocols/frame_decoder.hpp"

namespace imutrack::vectornav {

inline constexpr std::uint8_t kBinarySync = 0xFA;
inline constexpr std::uint8_t kAsciiStart = '$';
inline constexpr double kMicroteslaPerGauss = 100.0;

/// CRC-16/XMODEM (poly 0x1021, init 0, no reflection): 0x31C3 for "123456789".
std::uint16_t crc16(const std::uint8_t* data, std::size_t n);
/// 8-bit XOR of n bytes.
std::uint8_t xor8(const std::uint8_t* data, std::size_t n);

/// Size in bytes of field `bit` of group 1 or 3; 0 if unknown.
std::size_t field_bytes(int group, int bit);

struct Protocol {
  static constexpr std::string_view kName = "vectornav";
  static constexpr bool kGapsAreSeparators = false;
  static constexpr std::size_t kMaxFrameBytes = 256;  // the vendor library's own cap

  static const std::uint8_t* find_sync(const std::uint8_t* p, const std::uint8_t* end);
  FrameLength frame_length(const std::uint8_t* p, std::size_t available) const;
  static bool checksum_ok(const std::uint8_t* frame, std::size_t n);
  FrameResult decode(const std::uint8_t* frame, std::size_t n, double host_time_s,
                     DeviceSample& out);
};

using Decoder = FrameDecoder<Protocol>;

}  // namespace imutrack::vectornav
