// A device's own sample times made into one continuous timeline, whatever its clock does.
//
// A device clock can jump: a brown-out or firmware reset starts it at 0 again, a 32-bit counter
// wraps where the decoder could not see it, a glitch sends t = 1,000,009 s once, a text protocol
// sends "inf". Taken as they are, every later sample looks out of order (or the one after the
// glitch waits 11 days), and the estimate stops. So each step is checked against what it can be:
// - it must move forward. A time a little behind the previous one (less than the delivery
//   delay's spread) is a message that came out of order, as real Xsens streams interleave them:
//   that sample is left out (Placement::dropped). If the next one does not move past the
//   previous time either, the clock went back (a reset shortly after the last one) or is stuck,
//   and that next sample is a discontinuity. A time far behind is one at once;
// - it cannot outrun the host's clock: between two samples the device's time advances by what
//   the host saw pass between their arrivals, give or take how much the delivery delay can vary
//   (max_delay_spread_s: a USB adapter's latency timer, a host too busy to read for a while). A
//   real gap (samples lost on the line) passes: its arrivals are as far apart as its times.
// A discontinuity puts the sample one sample period after the previous one (two, when the sample
// before it was left out; the period learned from the steps that were continuous) and the
// timeline continues from there, so the tracker
// integrates that sample with the nominal period and the samples after it as the device spaces
// them. Before any period is known, the sample starts a new origin instead (Placement::restarted:
// the tracker resumes there). place() does not allocate, throw or log.
#pragma once

#include <cstdint>

namespace imutrack {

struct DeviceTimelineParams {
  /// How much more the device's clock may advance between two samples than the host saw between
  /// their arrivals, s: the spread of the delivery delay. USB adapters hold bytes up to 16 ms
  /// and a loaded host may not read for some hundreds of ms; a clock jump is seconds to days.
  double max_delay_spread_s = 1.0;
  /// The same as a fraction of the host's step: two crystals disagree by 100 ppm at most, so
  /// this only matters over long gaps.
  double max_rate_disagreement = 0.01;
};

class DeviceTimeline {
 public:
  enum class Placement : std::uint8_t {
    continuous,  ///< the device's own time, shifted by the offset of the last re-basing
    rebased,     ///< a discontinuity: one period after the previous sample
    restarted,   ///< a discontinuity before any period was known: a new origin
    dropped,     ///< a little behind the previous sample: out of order, to be left out
    unplaced,    ///< no finite time yet to start from: the sample cannot be placed (t is NaN)
  };
  struct Placed {
    double t_s;  ///< the sample's time on the timeline, s
    Placement placement;
  };

  explicit DeviceTimeline(DeviceTimelineParams params = {}) : params_(params) {}

  /// The timeline's time for a sample the device dated device_t_s (any double) that reached the
  /// host at arrival_s (host monotonic seconds; +inf when unknown: only the order is checked).
  Placed place(double device_t_s, double arrival_s);

  /// The device reconnected: its clock may have started over. The next sample is placed after
  /// the previous one by the time the host saw pass between their arrivals (not counted as a
  /// discontinuity: a reconnect is one already), and the timeline continues from it.
  void restart();

  std::uint64_t discontinuities() const { return discontinuities_; }
  std::uint64_t dropped() const { return dropped_; }  ///< samples placed as dropped
  /// The device's step at the last discontinuity, s (negative: back; NaN: a non-finite time).
  double last_discontinuity_s() const { return last_step_s_; }
  /// The sample period learned from continuous steps, s; 0 until the first one.
  double period_s() const { return period_s_; }

 private:
  bool continuous(double step_s, double arrival_step_s) const;
  bool out_of_order(double step_s) const;
  void learn_period(double step_s);
  Placed discontinuity(double device_t_s, double step_s, double arrival_step_s);

  DeviceTimelineParams params_;
  bool started_ = false;
  bool reconnected_ = false;        ///< restart() was called: the next sample is placed by the host
  double previous_device_t_s_ = 0;  ///< the last finite device time
  double previous_t_s_ = 0;         ///< the last time placed
  double previous_arrival_s_ = 0;
  double offset_s_ = 0;  ///< timeline time − device time, since the last re-basing
  double period_s_ = 0;
  bool dropped_previous_ = false;  ///< the previous sample was placed as dropped
  std::uint64_t discontinuities_ = 0;
  std::uint64_t dropped_ = 0;
  double last_step_s_ = 0;
};

}  // namespace imutrack
