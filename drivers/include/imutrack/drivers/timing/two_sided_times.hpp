// Offline, the times of a clockless stream can use the arrivals that came after each sample too:
// a sample was taken no later than any later chunk's arrival less the periods between them.
// SampleClock, causal, cannot know that a less delayed chunk is still to come, and runs late by
// up to the adapter's delay spread until one does (up to 1 ms behind a USB adapter at 100 Hz).
// TwoSidedTimes holds the causally timed samples for hold_s, and lowers each to the least of
// those bounds, B_k = min(own chunk's arrival, B_{k+1} − T): one backward pass a block. It lowers
// by at most half a period (more would mean a lost frame between, which the causal clock counts),
// and keeps the times increasing. `decode` and `replay` of a raw capture use it; the daemon
// cannot wait.
#pragma once

#include <cstddef>
#include <deque>

#include "imutrack/tracker/imu_sample.hpp"

namespace imutrack {

class TwoSidedTimes {
 public:
  /// hold_s: how far ahead the bounds look, s (the adapter's least delay comes back at least
  /// that often: 12.5 s for a crystal 80 ppm off).
  explicit TwoSidedTimes(double hold_s = 20.0) : hold_s_(hold_s) {}

  /// A causally timed sample; chunk_arrival_s is the arrival of the chunk it ended, or NaN if it
  /// was not a chunk's last sample. period_s: the clock's fitted period now.
  void push(const ImuSample& sample, double chunk_arrival_s, double period_s);
  /// The next sample whose time is final, if there is one: all of them once finish() was called.
  bool pop(ImuSample& out);
  /// The stream ended: every held sample may be popped.
  void finish();

 private:
  struct Held {
    ImuSample sample;
    double arrival_s;          ///< NaN: not a chunk's last sample
    double lowered_t_s = 0.0;  ///< the time the bounds allow (the backward pass)
  };
  void refine(std::size_t count);  ///< the backward pass over held_, finalising the first count

  double hold_s_;
  double period_s_ = 0.0;
  std::deque<Held> held_;
  std::size_t final_ = 0;  ///< held_[0, final_) are refined and may be popped
  double last_out_t_s_ = -1e300;
};

}  // namespace imutrack
