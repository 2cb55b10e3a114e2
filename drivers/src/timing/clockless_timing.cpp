#include "imutrack/drivers/timing/clockless_timing.hpp"

namespace imutrack {

namespace {
constexpr std::size_t kInitialCapacity = 1024;  ///< samples in one chunk, before any growth

// A decoder that skipped bytes may have lost a frame with them.
bool lost_bytes(const DecoderCounters& before, const DecoderCounters& after) {
  return after.bytes_skipped != before.bytes_skipped ||
         after.checksum_errors != before.checksum_errors ||
         after.truncated_frames != before.truncated_frames;
}
}  // namespace

ClocklessTiming::ClocklessTiming(SampleClockParams params) : params_(params), clock_(params) {
  collected_.reserve(kInitialCapacity);
  times_.resize(kInitialCapacity);
}

void ClocklessTiming::restart() {
  clock_ = SampleClock(params_);
  collected_.clear();
  waiting_ = 0;
}

void ClocklessTiming::feed(Decoder& decoder, std::span<const std::uint8_t> bytes, double arrival_s,
                           SampleSink& sink) {
  const DecoderCounters before = decoder.counters();
  decoder.feed(bytes, arrival_s, *this);
  std::size_t host_timed = 0;
  for (std::size_t i = waiting_; i < collected_.size(); ++i) {
    host_timed += collected_[i].has_gyro && collected_[i].imu.time_source == TimeSource::host;
  }
  if (times_.size() < clock_.pending() + host_timed) times_.resize(clock_.pending() + host_timed);
  const std::size_t timed =
      clock_.time_chunk(arrival_s, host_timed, times_, lost_bytes(before, decoder.counters()));
  if (timed == 0 && clock_.pending() > 0) {
    waiting_ = collected_.size();  // the first chunk: all of it waits for the period
    return;
  }
  std::size_t next_time = 0;
  for (DeviceSample& s : collected_) {
    if (s.has_gyro && s.imu.time_source == TimeSource::host) s.imu.t_s = times_[next_time++];
    sink.on_sample(s);
  }
  collected_.clear();
  waiting_ = 0;
}

}  // namespace imutrack
