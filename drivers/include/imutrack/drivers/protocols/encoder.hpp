// Protocol encoders: one ImuSample in, the bytes a device of that protocol would send for it out.
// The emulator speaks through them, and the round-trip tests check them against the decoders.
// Each protocol encodes what its decoder reads back: time, gyro, and accel and mag when the
// format carries them, in the format's own units and resolution.
#pragma once

#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "imutrack/drivers/protocols/decoder.hpp"
#include "imutrack/tracker/imu_sample.hpp"

namespace imutrack {

class Encoder {
 public:
  virtual ~Encoder() = default;
  /// Appends one sample's frame (or cycle of frames) to out.
  virtual void encode(const ImuSample& sample, std::vector<std::uint8_t>& out) = 0;
};

/// An encoder for a protocol from decoder_protocols(); nullptr for an unknown name. For ascii the
/// options' column list gives the line layout (std::invalid_argument for a bad one); for
/// vectornav, vectornav_ascii chooses the ASCII records over the binary output.
std::unique_ptr<Encoder> make_encoder(std::string_view protocol,
                                      const DecoderOptions& options = {});

namespace xsens {
/// MTData2 with PacketCounter, SampleTimeFine (t rounded to 0.1 ms), RateOfTurn and
/// Acceleration as float32.
void encode_mtdata2(const ImuSample& s, std::uint16_t packet_counter,
                    std::vector<std::uint8_t>& out);
}  // namespace xsens
namespace mip {
/// Set 0x80 with reference time (ns), scaled accel (g), gyro (rad/s) and mag (Gauss), float32.
void encode_sensor_data(const ImuSample& s, std::vector<std::uint8_t>& out);
}  // namespace mip
namespace vectornav {
/// Binary group 1 with TimeStartup, AngularRate, Accel and MagPres (float32).
void encode_binary(const ImuSample& s, std::vector<std::uint8_t>& out);
/// The ASCII $VNIMU record (mag G, accel m/s², gyro rad/s, temperature, pressure) with its XOR
/// checksum: about 110 bytes, and no time (a clockless stream).
void encode_ascii_imu(const ImuSample& s, std::vector<std::uint8_t>& out);
}  // namespace vectornav
namespace witmotion {
/// 11-byte 0x51 (accel) and 0x52 (gyro) frames: int16 at 16 g and 2000 °/s full scale, clipped.
void encode_frames(const ImuSample& s, std::vector<std::uint8_t>& out);
}  // namespace witmotion

}  // namespace imutrack
