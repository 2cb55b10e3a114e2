#include "imutrack/drivers/timing/two_sided_times.hpp"

#include <algorithm>
#include <cmath>

namespace imutrack {

void TwoSidedTimes::push(const ImuSample& sample, double chunk_arrival_s, double period_s) {
  if (sample.time_source != TimeSource::host && final_ == held_.size()) {
    held_.push_back({sample, chunk_arrival_s});  // a device's own time: final as it is
    ++final_;
    return;
  }
  held_.push_back({sample, chunk_arrival_s});
  if (period_s > 0.0) period_s_ = period_s;
  // Once twice hold_s is held, the older half has hold_s of arrivals after it: final.
  const double newest = held_.back().sample.t_s;
  if (newest - held_[final_].sample.t_s < 2.0 * hold_s_) return;
  std::size_t count = final_;
  while (count < held_.size() && newest - held_[count].sample.t_s >= hold_s_) ++count;
  refine(count);
}

void TwoSidedTimes::finish() {
  refine(held_.size());
}

bool TwoSidedTimes::pop(ImuSample& out) {
  if (final_ == 0) return false;
  out = held_.front().sample;
  held_.pop_front();
  --final_;
  return true;
}

void TwoSidedTimes::refine(std::size_t count) {
  const double period = period_s_;
  if (!(period > 0.0)) {
    final_ = count;
    return;
  }
  // B_k = min(arrival of k's chunk, B_{k+1} − T), from the newest held sample back.
  double bound = 1e300;
  for (std::size_t i = held_.size(); i-- > final_;) {
    Held& h = held_[i];
    if (std::isfinite(h.arrival_s)) bound = std::min(bound, h.arrival_s);
    if (i < count && h.sample.time_source == TimeSource::host) {
      const double lower_by = h.sample.t_s - bound;
      // More than half a period would be a frame lost in between (the indices are off by one
      // from there back): then the causal time stands.
      // (Less than a microsecond is the rounding of the period over the window, not a delay.)
      h.lowered_t_s = lower_by > 1e-6 && lower_by <= 0.5 * period ? bound : h.sample.t_s;
    }
    bound -= period;
  }
  // Increasing, as the causal times were: a lowered time that would come within half a period of
  // the one before keeps its causal time (later than that one's, and still before its bytes).
  for (std::size_t i = final_; i < count; ++i) {
    Held& h = held_[i];
    if (h.sample.time_source == TimeSource::host && h.lowered_t_s >= last_out_t_s_ + 0.5 * period) {
      h.sample.t_s = h.lowered_t_s;
    }
    last_out_t_s_ = h.sample.t_s;
  }
  final_ = count;
}

}  // namespace imutrack
