// WitMotion standard serial protocol (WT901, JY901, HWT901B, HWT905, WT61, BWT901CL, ...).
//
// 11-byte frames: 0x55 | TYPE | four int16 LE | SUM, where SUM is the low byte of the sum of the
// first ten bytes. Each frame carries one quantity: 0x51 accel (raw/32768·16 g), 0x52 angular rate
// (raw/32768·2000 °/s → rad/s), 0x53 roll/pitch/yaw (raw/32768·180°, Z-Y-X), 0x54 magnetic field
// (raw counts, a model-dependent unit: kMagUnit "counts"), 0x59 quaternion (raw/32768, q0
// scalar). A cycle of frames (0x51, 0x52, 0x53 ...) is combined into one sample. The decoder
// learns the cycle's last type from the first cycle and emits at it, with no waiting; until
// then, and whenever a frame is lost, it emits when the types start over. A cycle of one type
// (only 0x52 enabled) is learned at its second frame, which then gives two samples.
//
// 20-byte 0x61 frames (the BLE models, also over their USB serial): 0x55 0x61 | accel, gyro,
// angles as int16 LE, same scales, and no checksum. Their only protection is alignment. A
// candidate with another 0x55 0x61 inside it is accepted only if a third 0x55 0x61 follows it,
// which rejects the truncated frames that real streams contain.
//
// The protocol has no device time: samples are timed on arrival.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "imutrack/drivers/protocols/frame_decoder.hpp"

namespace imutrack::witmotion {

inline constexpr std::uint8_t kHeader = 0x55;
inline constexpr std::uint8_t kCombined = 0x61;
inline constexpr std::uint8_t kRegisterReply = 0x71;  ///< 20 bytes, no checksum: counted as unknown
inline constexpr double kStandardGravity = 9.80665;
inline constexpr double kAccelFullScaleG = 16.0;
inline constexpr double kGyroFullScaleDegS = 2000.0;
inline constexpr double kAngleFullScaleDeg = 180.0;

enum FrameType : std::uint8_t {
  kTime = 0x50,
  kAccel = 0x51,
  kGyro = 0x52,
  kAngle = 0x53,
  kMag = 0x54,
  kQuaternion = 0x59,
};

struct Protocol {
  static constexpr std::string_view kName = "witmotion";
  static constexpr std::string_view kMagUnit = "counts";
  static constexpr bool kGapsAreSeparators = false;
  static constexpr std::size_t kMaxFrameBytes = 22;

  static const std::uint8_t* find_sync(const std::uint8_t* p, const std::uint8_t* end);
  FrameLength frame_length(const std::uint8_t* p, std::size_t available) const;
  static bool checksum_ok(const std::uint8_t* frame, std::size_t n);
  FrameResult decode(const std::uint8_t* frame, std::size_t n, double host_time_s,
                     DeviceSample& out);
  /// The stream offset of the frame decode() gets next: a cycle's sample carries its first
  /// frame's (DeviceSample::frame_offset), the earliest of its bytes.
  void set_frame_offset(std::uint64_t offset) { frame_offset_ = offset; }
  /// A second sample from the frame decode() just had: when the cycle is one frame long, the
  /// frame that shows it (the types starting over) both ends the previous cycle and is a whole
  /// cycle itself.
  bool take_completed(DeviceSample& out);

 private:
  void start_cycle();

  std::uint64_t frame_offset_ = 0;
  DeviceSample group_;  ///< the cycle being assembled
  bool group_has_data_ = false;
  std::uint8_t previous_type_ = 0;    ///< type of the previous 11-byte frame in this cycle
  std::uint8_t cycle_last_type_ = 0;  ///< learned last type of a cycle; 0 until learned
  std::uint8_t highest_type_ = 0;     ///< highest type seen in the current cycle
  bool group_complete_ = false;       ///< group_ is a whole cycle waiting for take_completed
};

using Decoder = FrameDecoder<Protocol>;

}  // namespace imutrack::witmotion
