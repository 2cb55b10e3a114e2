#include "imutrack/drivers/timing/clockless_timing.hpp"

#include <algorithm>
#include <limits>

namespace imutrack {

namespace {
constexpr std::size_t kInitialCapacity = 1024;  ///< samples in one chunk, before any growth
// A UART's clock may be a few percent off its nominal rate (receivers sample mid-bit and
// tolerate about that much): the bound takes a byte to be this much shorter than nominal.
constexpr double kLineRateTolerance = 1.03;
// Bytes that may have been sent before the stream's first chunk arrived and still come after
// it: what the tty layer (n_tty: 4 KB) and the adapter (an FTDI chip: 512 bytes) held when
// reading began.
constexpr double kBacklogBytes = 4608.0;
constexpr double kNever = std::numeric_limits<double>::infinity();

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
  too_fast_ = started_ = has_previous_chunk_ = false;
  bytes_after_first_ = 0;
}

void ClocklessTiming::set_line_rate(double baud) {
  byte_time_s_ = baud > 0 ? 10.0 / (baud * kLineRateTolerance) : 0.0;
  restart();
}

void ClocklessTiming::check_line_rate(std::size_t bytes, double arrival_s) {
  if (!started_) {
    started_ = true;
    first_arrival_s_ = arrival_s;
    return;
  }
  // Every byte after the first chunk's was sent after it (or was held with it: the backlog);
  // more than the line carries in the time since means the rate set is not the line's.
  bytes_after_first_ += bytes;
  const double needed_s = (static_cast<double>(bytes_after_first_) - kBacklogBytes) * byte_time_s_;
  if (needed_s > arrival_s - first_arrival_s_) {
    // The bounds so far were too early by as much as the rate is off: the clock forgets what
    // they taught it (its period, its least-delay line) and starts again from the arrivals.
    too_fast_ = true;
    if (clock_.pending() == 0) clock_.start_over(params_);
  }
}

void ClocklessTiming::feed(Decoder& decoder, std::span<const std::uint8_t> bytes, double arrival_s,
                           SampleSink& sink) {
  const DecoderCounters before = decoder.counters();
  decoder.feed(bytes, arrival_s, *this);
  if (byte_time_s_ > 0.0 && !too_fast_) check_line_rate(bytes.size(), arrival_s);
  std::size_t host_timed = 0;
  const DeviceSample* first = nullptr;  // the chunk's first and last host-timed samples
  const DeviceSample* last = nullptr;
  for (std::size_t i = waiting_; i < collected_.size(); ++i) {
    if (collected_[i].has_gyro && collected_[i].imu.time_source == TimeSource::host) {
      ++host_timed;
      if (!first) first = &collected_[i];
      last = &collected_[i];
    }
  }
  const bool lost = lost_bytes(before, decoder.counters());
  last_sent_by_s_ = arrival_s;
  first_sent_by_s_ = kNever;
  if (last && times_by_bytes()) {
    // The last sample's frame began no later than its bytes to the chunk's end took to send.
    last_sent_by_s_ -= static_cast<double>(decoder.bytes_fed() - last->frame_offset) * byte_time_s_;
    // The first one's may have begun in the previous chunk, whose end then tells more: the bytes
    // of it there were sent before that chunk arrived (a packet filled by a frame's first bytes
    // left without the frame before). Not after bytes were lost: a frame may be missing between.
    if (has_previous_chunk_ && !lost && first->frame_offset < previous_end_offset_) {
      first_sent_by_s_ =
          previous_arrival_s_ -
          static_cast<double>(previous_end_offset_ - first->frame_offset) * byte_time_s_;
    }
  }
  has_previous_chunk_ = true;
  previous_end_offset_ = decoder.bytes_fed();
  previous_arrival_s_ = arrival_s;
  if (times_.size() < clock_.pending() + host_timed) times_.resize(clock_.pending() + host_timed);
  // A chunk that ends inside a frame was sent when that frame's first bytes filled its packet:
  // the last complete frame waited for them, and its bound is no measure of the delay.
  const ChunkBounds bounds{.last_s = last_sent_by_s_,
                           .first_s = first_sent_by_s_,
                           .last_is_delay = !times_by_bytes() || decoder.bytes_pending() == 0};
  const std::size_t timed = clock_.time_chunk(bounds, host_timed, times_, lost);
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
