#include "imutrack/drivers/timing/decoded_sample_source.hpp"

#include <cmath>

#include "imutrack/logs/io_error.hpp"

namespace imutrack {

DecodedSampleSource::DecodedSampleSource(std::unique_ptr<ByteSource> bytes,
                                         std::unique_ptr<Decoder> decoder, bool has_receive_times)
    : bytes_(std::move(bytes)),
      decoder_(std::move(decoder)),
      has_receive_times_(has_receive_times),
      chunk_(64 * 1024) {}

void DecodedSampleSource::set_line_rate(double baud) {
  timing_.set_line_rate(baud);
}

void DecodedSampleSource::on_sample(const DeviceSample& s) {
  if (!s.has_gyro) {
    ++without_gyro_;
    return;
  }
  if (s.imu.time_source == TimeSource::host && !has_receive_times_) {
    untimed_ = true;  // reported by next(): the decoder's feed() must not be thrown through
    return;
  }
  // Host-timed samples are their own arrivals; without receive times only the order is checked.
  const double arrival_s = s.imu.time_source == TimeSource::host ? s.imu.t_s
                           : has_receive_times_                  ? chunk_arrival_s_
                                                                 : HUGE_VAL;
  const DeviceTimeline::Placed placed = timeline_.place(s.imu.t_s, arrival_s);
  if (placed.placement == DeviceTimeline::Placement::dropped) return;
  fed_.push_back(s.imu);
  fed_.back().t_s = placed.t_s;
}

bool DecodedSampleSource::next(ImuSample& sample) {
  while (next_ready_ == ready_.size()) {
    ready_.clear();
    next_ready_ = 0;
    if (ended_) return false;
    const ReadResult r = bytes_->read(chunk_, 1.0);
    if (r.status == ReadResult::error) throw IoError(bytes_->describe() + ": " + r.message);
    if (r.status == ReadResult::gone) {
      ended_ = true;
      two_sided_.finish();
      for (ImuSample s; two_sided_.pop(s);) ready_.push_back(s);
      continue;
    }
    if (r.status == ReadResult::data) {
      const auto bytes = std::span(chunk_).first(r.bytes);
      fed_.clear();
      chunk_arrival_s_ = r.host_time_s;
      if (has_receive_times_) {
        timing_.feed(*decoder_, bytes, r.host_time_s, *this);
      } else {
        decoder_->feed(bytes, r.host_time_s, *this);  // device times, or none to be had
      }
      // The first and last samples of the chunk were taken by the bounds it gave them.
      for (std::size_t i = 0; i < fed_.size(); ++i) {
        double bound = std::nan("");
        if (fed_[i].time_source == TimeSource::host) {
          if (i + 1 == fed_.size()) bound = timing_.last_sent_by_s();
          if (i == 0) bound = std::fmin(bound, timing_.first_sent_by_s());  // fmin: NaN-aware
          if (std::isinf(bound)) bound = std::nan("");
        }
        two_sided_.push(fed_[i], bound, timing_.clock().period_s());
      }
      for (ImuSample s; two_sided_.pop(s);) ready_.push_back(s);
      if (untimed_) {
        throw IoError(bytes_->describe() + ": " + std::string(decoder_->protocol()) +
                      " samples carry no device time, and a plain dump has no receive times: "
                      "record a raw capture instead");
      }
    }
  }
  sample = ready_[next_ready_++];
  return true;
}

}  // namespace imutrack
