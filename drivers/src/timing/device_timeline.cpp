#include "imutrack/drivers/timing/device_timeline.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace imutrack {

namespace {

/// A step that restarts the timeline still moves it forward, by at least this, s: a time that
/// repeats would be refused downstream.
constexpr double kLeastRestartStep_s = 1e-6;
/// The learned period follows the continuous steps with this weight each (a 16-sample memory:
/// enough to average a jittery device clock, short enough to follow a changed output rate).
constexpr double kPeriodWeight = 1.0 / 16.0;

}  // namespace

DeviceTimeline::Placed DeviceTimeline::place(double device_t_s, double arrival_s) {
  if (!started_) {
    if (!std::isfinite(device_t_s)) {
      return {std::numeric_limits<double>::quiet_NaN(), Placement::unplaced};
    }
    started_ = true;
    offset_s_ = 0;
    previous_device_t_s_ = previous_t_s_ = device_t_s;
    previous_arrival_s_ = arrival_s;
    return {device_t_s, Placement::continuous};
  }
  const double step_s = device_t_s - previous_device_t_s_;
  const double arrival_step_s = arrival_s - previous_arrival_s_;
  previous_arrival_s_ = arrival_s;
  if (reconnected_ && std::isfinite(device_t_s)) {
    // The device's clock may have started over while it was away: the host's says how long that
    // was.
    reconnected_ = dropped_previous_ = false;
    previous_device_t_s_ = device_t_s;
    previous_t_s_ += std::fmax(arrival_step_s, kLeastRestartStep_s);
    offset_s_ = previous_t_s_ - device_t_s;
    return {previous_t_s_, Placement::continuous};
  }
  if (!continuous(step_s, arrival_step_s)) {
    if (out_of_order(step_s)) {
      dropped_previous_ = true;
      ++dropped_;
      return {std::numeric_limits<double>::quiet_NaN(), Placement::dropped};
    }
    return discontinuity(device_t_s, step_s, arrival_step_s);
  }
  dropped_previous_ = false;
  learn_period(step_s);
  previous_device_t_s_ = device_t_s;
  previous_t_s_ = device_t_s + offset_s_;
  return {previous_t_s_, Placement::continuous};
}

bool DeviceTimeline::continuous(double step_s, double arrival_step_s) const {
  if (!(step_s > 0)) return false;  // a NaN step (a non-finite time) too
  if (!std::isfinite(arrival_step_s)) return true;
  const double most_s = std::max(arrival_step_s, 0.0) * (1 + params_.max_rate_disagreement) +
                        params_.max_delay_spread_s;
  return step_s <= most_s;
}

bool DeviceTimeline::out_of_order(double step_s) const {
  return !dropped_previous_ && step_s <= 0 && step_s > -params_.max_delay_spread_s;
}

void DeviceTimeline::learn_period(double step_s) {
  // A step of a lost sample or more (a gap) says nothing of the period.
  if (period_s_ == 0) {
    period_s_ = step_s;
  } else if (step_s < 1.5 * period_s_) {
    period_s_ += kPeriodWeight * (step_s - period_s_);
  }
}

DeviceTimeline::Placed DeviceTimeline::discontinuity(double device_t_s, double step_s,
                                                     double arrival_step_s) {
  ++discontinuities_;
  last_step_s_ = step_s;
  Placed placed{0, period_s_ > 0 ? Placement::rebased : Placement::restarted};
  const double slots = dropped_previous_ ? 2 : 1;  // the sample left out had its period too
  dropped_previous_ = false;
  const double advance_s =
      period_s_ > 0 ? slots * period_s_ : std::fmax(arrival_step_s, kLeastRestartStep_s);
  placed.t_s = previous_t_s_ + advance_s;
  if (std::isfinite(device_t_s)) {
    previous_device_t_s_ = device_t_s;
    offset_s_ = placed.t_s - device_t_s;
  } else {
    // The timeline goes on from the last finite time, as if this sample had been dated so.
    previous_device_t_s_ += advance_s;
  }
  previous_t_s_ = placed.t_s;
  return placed;
}

void DeviceTimeline::restart() {
  reconnected_ = started_;
}

}  // namespace imutrack
