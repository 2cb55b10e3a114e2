// Xsens / Movella MT binary protocol, MTData2 measurement messages (MTi 1/10/100/300/600 series).
//
//   0xFA 0xFF MID LEN [LEN_H LEN_L if LEN = 0xFF] DATA CS
//
// The checksum makes the sum of every byte from 0xFF through CS zero mod 256. MTData2 (MID 0x36)
// data is a run of packets XDI (u16) | size (u8) | value. The low bits of the XDI give the number
// format: float32, fixed 12.20, fixed 16.32 or float64. The size byte, not the format, gives the
// length (Xsens sends BaroPressure as 4 bytes even when float64 is requested). All values are
// big-endian.
//
// To the sample: RateOfTurn (rad/s) → gyro, Acceleration (m/s²) → accel, SampleTimeFine (10 kHz,
// 32-bit, wraps unrolled) → device time, PacketCounter (16-bit, unrolled), DeltaQ → delta_q,
// DeltaV → delta_v, Quaternion → orientation, MagneticField → mag in Xsens' arbitrary units
// (normalised to the field where the device was calibrated: about 1), not µT.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "imutrack/drivers/protocols/clock_unwrapper.hpp"
#include "imutrack/drivers/protocols/frame_decoder.hpp"

namespace imutrack::xsens {

inline constexpr std::uint8_t kPreamble = 0xFA;
inline constexpr std::uint8_t kBusMaster = 0xFF;
inline constexpr std::uint8_t kMidMtData2 = 0x36;
inline constexpr double kSampleTimeFineHz = 10000.0;

/// Data identifiers (XDI) with the format and frame bits (the low nibble) cleared.
enum Xdi : std::uint16_t {
  kPacketCounter = 0x1020,
  kSampleTimeFine = 0x1060,
  kQuaternion = 0x2010,
  kDeltaV = 0x4010,
  kAcceleration = 0x4020,
  kRateOfTurn = 0x8020,
  kDeltaQ = 0x8030,
  kMagneticField = 0xC020,
};

/// Sum of bytes from BID up to (not including) the checksum, and the checksum that completes it.
std::uint8_t checksum_for(const std::uint8_t* from_bid, std::size_t n);

struct Protocol {
  static constexpr std::string_view kName = "xsens";
  static constexpr std::string_view kMagUnit = "arbitrary";
  /// Real MTData2 messages are a few hundred bytes; the cap keeps a corrupted extended length
  /// from stalling the stream.
  static constexpr std::size_t kMaxPayloadBytes = 2048;
  static constexpr bool kGapsAreSeparators = false;
  static constexpr std::size_t kMaxFrameBytes = 6 + kMaxPayloadBytes + 1;
  static const std::uint8_t* find_sync(const std::uint8_t* p, const std::uint8_t* end);
  FrameLength frame_length(const std::uint8_t* p, std::size_t available) const;
  static bool checksum_ok(const std::uint8_t* frame, std::size_t n);
  FrameResult decode(const std::uint8_t* frame, std::size_t n, double host_time_s,
                     DeviceSample& out);

 private:
  ClockUnwrapper<16> packet_counter_;
  ClockUnwrapper<32> sample_time_fine_;
};

using Decoder = FrameDecoder<Protocol>;

}  // namespace imutrack::xsens
