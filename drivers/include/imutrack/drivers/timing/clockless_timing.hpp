// Gives the samples of a device without a clock their times, between a decoder and whatever
// consumes its samples (the daemon, replay of a capture). It collects what one Decoder::feed()
// delivers, then times the host-timed samples with a SampleClock from the chunk's arrival, and
// passes every sample on in order. Samples with a device time pass through untouched: a device's
// own clock or counter always wins.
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

  const SampleClock& clock() const { return clock_; }

 private:
  void on_sample(const DeviceSample& s) override { collected_.push_back(s); }

  SampleClockParams params_;
  SampleClock clock_;
  std::vector<DeviceSample> collected_;  ///< this chunk's samples (and any still waiting)
  std::vector<double> times_;
  std::size_t waiting_ = 0;  ///< collected_[0, waiting_) wait for the period to be known
};

}  // namespace imutrack
