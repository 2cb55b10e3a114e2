// Gives the samples of a device without a clock their times, between a decoder and whatever
// consumes its samples (the daemon, replay of a capture). It collects what one Decoder::feed()
// delivers, then times the host-timed samples with a SampleClock from the chunk's arrival, and
// passes every sample on in order. Samples with a device time pass through untouched: a device's
// own clock or counter always wins.
//
// With the line's rate known (set_line_rate), the bytes around a sample tighten what its
// chunk's arrival says. A UART sends a frame's bytes one after another, no faster than a byte
// time each, from when the frame is ready; so a frame followed by b bytes to the end of a chunk
// began no later than that chunk's arrival less b byte times:
// - the chunk's last sample, by the bytes from its frame's start to the chunk's end;
// - its first sample, when its frame began in the previous chunk, by the previous chunk's
//   arrival less the frame's bytes in it.
// The second is what an adapter that fills 62-byte packets calls for: a packet that a frame's
// first bytes completed left at once, and its arrival says within a byte time when that frame
// began; the frame itself waits for the next packet, a period or more (by the arrivals alone,
// the ascii stream's 33-byte lines at 100 Hz were 6 ms late for their first 1.6 s, until the
// packets' beat with the lines brought a chunk that ended with a line). Each bound only ever lowers
// an arrival the clock takes, never below when the frame began, so the clock's model holds as it
// is. Bytes that came faster than the line carries (a pseudo-terminal written at another rate than
// the one set) switch the bounds off for the stream, and the clock starts over from the arrivals:
// times_by_bytes().
#pragma once

#include <cstddef>
#include <vector>

#include "imutrack/drivers/protocols/decoder.hpp"
#include "imutrack/drivers/protocols/device_sample.hpp"
#include "imutrack/drivers/timing/sample_clock.hpp"

namespace imutrack {

class ClocklessTiming final : public SampleSink {
 public:
  explicit ClocklessTiming(SampleClockParams params = {});

  /// Feeds one chunk through decoder and hands its samples, timed, to sink, in order. Samples
  /// of the very first chunk may wait for the second (see SampleClock::time_chunk). No
  /// allocation once the buffers have grown to the largest chunk.
  void feed(Decoder& decoder, std::span<const std::uint8_t> bytes, double arrival_s,
            SampleSink& sink);

  /// A new stream (a reconnect): the device's timing starts over.
  void restart();

  /// The serial line's rate, bits/s (10 bits a byte: 8N1; more bits a byte only loosen the
  /// bound). 0, the default, times by the arrivals alone.
  void set_line_rate(double baud);

  const SampleClock& clock() const { return clock_; }
  /// When the last chunk's last timed sample was taken by at the latest, s: its arrival, or
  /// earlier by the bytes behind it (TwoSidedTimes bounds it with this) ...
  double last_sent_by_s() const { return last_sent_by_s_; }
  /// ... and its first one, by the previous chunk's end; +inf when that tells nothing.
  double first_sent_by_s() const { return first_sent_by_s_; }
  /// Whether the bytes' bound is in use: a line rate is set and the bytes never came faster.
  bool times_by_bytes() const { return byte_time_s_ > 0.0 && !too_fast_; }

 private:
  void on_sample(const DeviceSample& s) override { collected_.push_back(s); }
  /// Switches the bytes' bound off when more bytes came than the line carries.
  void check_line_rate(std::size_t bytes, double arrival_s);

  SampleClockParams params_;
  SampleClock clock_;
  std::vector<DeviceSample> collected_;  ///< this chunk's samples (and any still waiting)
  std::vector<double> times_;
  std::size_t waiting_ = 0;   ///< collected_[0, waiting_) wait for the period to be known
  double byte_time_s_ = 0.0;  ///< s a byte on the line; 0: unknown
  bool too_fast_ = false;     ///< more bytes came than the line carries: the rate set is wrong
  bool started_ = false;      ///< first_arrival_s_ and bytes_after_first_ count
  double first_arrival_s_ = 0.0;
  std::uint64_t bytes_after_first_ = 0;  ///< bytes of the chunks after the stream's first one
  double last_sent_by_s_ = 0.0;
  double first_sent_by_s_ = 0.0;
  bool has_previous_chunk_ = false;        ///< the two below are set
  std::uint64_t previous_end_offset_ = 0;  ///< bytes fed to the decoder by the previous chunk's end
  double previous_arrival_s_ = 0.0;
};

}  // namespace imutrack
