// Samples decoded from a byte source: a raw capture or plain dump offline, for `decode` and
// `replay --protocol`. Only samples with a rate reach the caller. A device without a clock gets
// its times from the capture's receive times as the daemon gives them (ClocklessTiming), then
// refined with the arrivals after each sample too (TwoSidedTimes: offline, nothing waits). Device
// times go through the same DeviceTimeline as the daemon's: a sample slightly out of order (real
// Xsens streams interleave messages so) is dropped and counted, a clock that jumps or restarts is
// re-based and counted.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "imutrack/drivers/protocols/decoder.hpp"
#include "imutrack/drivers/serial/byte_source.hpp"
#include "imutrack/drivers/timing/clockless_timing.hpp"
#include "imutrack/drivers/timing/device_timeline.hpp"
#include "imutrack/drivers/timing/two_sided_times.hpp"
#include "imutrack/logs/sample_source.hpp"

namespace imutrack {

class DecodedSampleSource final : public SampleSource, private SampleSink {
 public:
  /// `has_receive_times`: whether the source's chunks carry real receive times (a capture does,
  /// a plain dump does not; a protocol without a device clock then cannot be timed).
  DecodedSampleSource(std::unique_ptr<ByteSource> bytes, std::unique_ptr<Decoder> decoder,
                      bool has_receive_times);

  bool next(ImuSample& sample) override;
  /// The serial line's rate, bits/s, as the capture recorded it (ClocklessTiming::set_line_rate):
  /// the bytes behind a sample then bound its time too.
  void set_line_rate(double baud);

  const DecoderCounters& decoder_counters() const { return decoder_->counters(); }
  std::string mag_unit() const { return std::string(decoder_->mag_unit()); }
  std::uint64_t out_of_order() const { return timeline_.dropped(); }
  /// Jumps of the device's clock that re-based its times (DeviceTimeline).
  std::uint64_t time_discontinuities() const { return timeline_.discontinuities(); }
  std::uint64_t without_gyro() const { return without_gyro_; }
  const SampleClock& clock() const { return timing_.clock(); }
  const ByteSource& bytes() const { return *bytes_; }

 private:
  void on_sample(const DeviceSample& s) override;

  std::unique_ptr<ByteSource> bytes_;
  std::unique_ptr<Decoder> decoder_;
  ClocklessTiming timing_;
  TwoSidedTimes two_sided_;
  std::vector<ImuSample> fed_;  ///< what one chunk's feed gave, before two_sided_
  bool has_receive_times_;
  std::vector<std::uint8_t> chunk_;
  std::vector<ImuSample> ready_;
  std::size_t next_ready_ = 0;
  bool ended_ = false;
  bool untimed_ = false;  ///< a host-timed sample came from a source without receive times
  DeviceTimeline timeline_;
  double chunk_arrival_s_ = 0.0;  ///< the receive time of the chunk being decoded
  std::uint64_t without_gyro_ = 0;
};

}  // namespace imutrack
