// A protocol decoder: bytes in, any chunking, samples out. Push-based and incremental: feed()
// whatever the byte source read, and every complete, valid measurement frame in it reaches the
// sink. After corruption it resynchronises by rescanning from the byte after a bad sync, so a real
// frame that starts inside a corrupted one is not lost. It never reads past its buffer and caps
// every length field. feed() does not allocate, throw or log.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "imutrack/drivers/protocols/device_sample.hpp"

namespace imutrack {

struct DecoderCounters {
  std::uint64_t frames = 0;            ///< frames with a valid checksum
  std::uint64_t samples = 0;           ///< measurement frames delivered to the sink
  std::uint64_t checksum_errors = 0;   ///< candidate frames whose checksum failed
  std::uint64_t bytes_skipped = 0;     ///< bytes discarded while looking for a frame
  std::uint64_t unknown_messages = 0;  ///< valid frames of a type the decoder does not use
  /// length field over its cap, or a field overrunning its frame
  std::uint64_t truncated_frames = 0;

  /// Adds another decoder's counts (the daemon sums them over reconnections).
  DecoderCounters& operator+=(const DecoderCounters& o) {
    frames += o.frames, samples += o.samples, checksum_errors += o.checksum_errors;
    bytes_skipped += o.bytes_skipped, unknown_messages += o.unknown_messages;
    truncated_frames += o.truncated_frames;
    return *this;
  }
};

class Decoder {
 public:
  virtual ~Decoder() = default;

  /// Feeds bytes received at host_time_s (host monotonic clock, seconds); decoded samples go to
  /// sink before feed() returns. A frame split across calls is decoded when its last byte arrives.
  virtual void feed(std::span<const std::uint8_t> bytes, double host_time_s, SampleSink& sink) = 0;

  virtual const DecoderCounters& counters() const = 0;
  /// Bytes fed so far, in every call since the decoder was made (DeviceSample::frame_offset
  /// counts from the same start).
  virtual std::uint64_t bytes_fed() const = 0;
  /// Bytes held for a frame not complete yet (the start of the next one, after a feed).
  virtual std::size_t bytes_pending() const = 0;
  /// The protocol's command-line name ("xsens", "mip", ...).
  virtual std::string_view protocol() const = 0;
  /// The unit of the samples' field (ImuSample::mag_uT): "uT", or for devices that report no
  /// physical unit "arbitrary" (Xsens: 1 is the field where it was calibrated) or "counts"
  /// (WitMotion). 9D uses the field's direction and relative norm only, so any unit serves; a
  /// recording notes it in its metadata (`# mag_unit: ...`).
  virtual std::string_view mag_unit() const { return "uT"; }
};

/// The protocols on the command line, in the order `imutrack --help` lists them.
const std::vector<std::string>& decoder_protocols();

/// Settings some protocols need.
struct DecoderOptions {
  /// The ascii protocol's line layout: a column list such as "t:ms,gx:dps,gy:dps,gz:dps", or
  /// "motioncal" (see ascii_lines.hpp).
  std::string ascii_columns = "motioncal";
  /// For an encoder (the emulator): VectorNav writes ASCII $VNIMU records, not its binary output.
  /// The decoder reads both on one port, so it needs no option.
  bool vectornav_ascii = false;
};

/// A decoder for a protocol name from decoder_protocols(); nullptr for an unknown name. Throws
/// std::invalid_argument for options the protocol cannot use (a bad column list).
std::unique_ptr<Decoder> make_decoder(std::string_view protocol,
                                      const DecoderOptions& options = {});

}  // namespace imutrack
