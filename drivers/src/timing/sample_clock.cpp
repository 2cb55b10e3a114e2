#include "imutrack/drivers/timing/sample_clock.hpp"

#include <algorithm>
#include <cmath>

namespace imutrack {

namespace {
// Two samples never share a time, even when a chunk arrives at the very time of the one before
// (a coarse host clock): they are then this far apart, s.
constexpr double kMinSpacing_s = 1e-9;
// A full-speed USB frame, s: an adapter's packets leave on its boundaries.
constexpr double kUsbFrame_s = 1e-3;
// The most creep while the fit is young (SampleClockParams::creep).
constexpr double kMostCreep = 5e-2;
}  // namespace

void SampleClock::start_over(const SampleClockParams& params) {
  const SampleClockCounters counters = counters_;
  *this = SampleClock(params);
  counters_ = counters;
}

std::size_t SampleClock::time_chunk(const ChunkBounds& bounds, std::size_t n, std::span<double> out,
                                    bool bytes_lost) {
  const double arrival_s = bounds.last_s;
  if (bytes_lost && started_) watch_from(arrival_s, false);
  if (n == 0) return 0;
  if (!started_) {
    const std::size_t total = pending_n_ + n;
    if (total == 1) {
      out[0] = std::min(arrival_s, bounds.first_s);
      started_ = true;
      last_t_s_ = out[0];
      index_ = 0.0;
      fit(out[0], index_, arrival_s);
      counters_.samples = 1;
      return 1;
    }
    if (pending_n_ == 0 || !(arrival_s > pending_arrival_s_)) {
      // One chunk with several samples tells no period: they wait for the next chunk.
      pending_n_ = total;
      pending_arrival_s_ = arrival_s;
      return 0;
    }
    // The new chunk's samples were taken after the pending ones: the time between the chunks
    // over their count is the first estimate of the period, or the time to its first sample
    // when that is bounded and shorter (a looser bound on the pending ones would spread them back
    // by too long a period: too early).
    period_s_ = std::min((arrival_s - pending_arrival_s_) / static_cast<double>(n),
                         bounds.first_s - pending_arrival_s_);
    for (std::size_t j = 0; j < pending_n_; ++j) {
      out[j] = pending_arrival_s_ - static_cast<double>(pending_n_ - 1 - j) * period_s_;
    }
    started_ = true;
    last_t_s_ = pending_arrival_s_;
    index_ = static_cast<double>(pending_n_ - 1);
    fit(pending_arrival_s_, index_, pending_arrival_s_);
    counters_.samples = pending_n_;
    const std::size_t first = pending_n_;
    pending_n_ = 0;
    return first + time_with_period(bounds, n, out.data() + first);
  }
  return time_with_period(bounds, n, out.data());
}

double SampleClock::ChunkLatest::operator()(std::size_t j) const {
  const auto jd = static_cast<double>(j);
  return std::min(arrival_s - (static_cast<double>(n - 1) - jd) * period_s,
                  first_sent_by_s + jd * period_s);
}

std::size_t SampleClock::time_with_period(const ChunkBounds& bounds, std::size_t n, double* out) {
  const double arrival_s = bounds.last_s;
  if (!(period_s_ > 0.0)) {  // one sample so far: the first chunk after it tells the period
    period_s_ = std::max((arrival_s - last_t_s_) / static_cast<double>(n), kMinSpacing_s);
  }
  const double period = period_s_;
  const double step = period * (1.0 + creep_);
  const ChunkLatest latest{arrival_s, bounds.first_s, period, n};
  const double earliest_first = last_t_s_ + (1.0 + skip_) * step;
  const double late_s = latest(0) - earliest_first;
  if (late_s > params_.max_delay_s && late_s <= params_.pause_s) {
    // Later than any transport delay: a read a busy host held up (every sample is in it or in
    // the next chunks) or a short pause of the sensor (the samples between were never taken).
    // Only the next windows tell: if every chunk of them comes this late, periods are missing.
    ++counters_.late_reads;
    if (loss_blocks_left_ == 0) watch_from(arrival_s, true);
  }
  if (late_s > params_.pause_s) {
    place_after_pause(latest, out);
  } else if (latest(0) <= last_t_s_) {
    // More samples than the period fits between the previous sample and this arrival (the fit
    // is off, early on): spread them evenly up to the arrival.
    const double spacing =
        std::max((latest(n - 1) - last_t_s_) / static_cast<double>(n), kMinSpacing_s);
    for (std::size_t j = 0; j < n; ++j) out[j] = last_t_s_ + static_cast<double>(j + 1) * spacing;
    raise_s_ = 0.0;
  } else {
    place_under_line(latest, step, out);
  }
  index_ += skip_ + static_cast<double>(n);
  skip_ = 0.0;
  last_t_s_ = out[n - 1];
  counters_.samples += n;
  learn_from_chunk(bounds, n, period, out);
  return n;
}

void SampleClock::place_after_pause(const ChunkLatest& latest, double* out) {
  // A pause (or a long loss): the chunk's samples are placed at their latest, and the periods
  // between are counted as missing.
  // The first chunk after it arrives later than its sample by the transport delay, which
  // can be most of a period above the least (an adapter's latency timer at 100 Hz): a count
  // rounded down from up to 0.9 of a period over, not to the nearest.
  const double missing =
      std::max(0.0, std::floor((latest(0) - last_t_s_) / latest.period_s + 0.1) - 1.0);
  ++counters_.pauses;
  // The stream starts again with a phase of its own: the least-delay line is learnt anew.
  envelope_count_ = 0;
  envelope_block_empty_ = true;
  envelope_period_s_ = 0.0;
  counters_.missing_periods += static_cast<std::uint64_t>(missing);
  index_ += missing;
  for (std::size_t j = 0; j < latest.n; ++j) out[j] = latest(j);
  raise_s_ = 0.0;
}

void SampleClock::place_under_line(const ChunkLatest& latest, double step, double* out) {
  // Never above the remembered least-delay line; coming down to it at most half a period a
  // sample, so the intervals the tracker sees stay positive and near the period.
  // The line rises by the period plus its uncertainty (the creep beyond its floor: three
  // standard errors while the fit is young): extrapolated from a block seconds back, a young
  // period's own error would put it below the samples.
  const double period = latest.period_s;
  const double line_step = period * (1.0 + std::max(creep_ - params_.creep, 0.0));
  const double line_s = least_delay_offset_s(line_step);
  const double first_index = index_ + skip_ + 1.0;
  double t = last_t_s_ + skip_ * period;
  for (std::size_t j = 0; j < latest.n; ++j) {
    const double line = line_s + (first_index + static_cast<double>(j)) * line_step;
    const double lift = std::min(raise_s_, 0.5 * period);
    const double wanted = t + step + lift;
    const double next = std::max(std::min({wanted, latest(j), line}), t + 0.5 * period);
    raise_s_ = next < wanted ? 0.0 : raise_s_ - lift;  // a bound met: no further to go
    out[j] = std::min(next, latest(j));
    t = out[j];
  }
}

void SampleClock::learn_from_chunk(const ChunkBounds& bounds, std::size_t n, double period,
                                   const double* out) {
  // The chunk as one point of the line (a sample's index, the time it was taken by at the
  // latest): its last sample at its bound, or its first at its own when that says more or the
  // last one's is no delay. Never extrapolated with the period, which is what the points fit.
  const double arrival_s = bounds.last_s, first_sent_by_s = bounds.first_s;
  const bool by_first =
      std::isfinite(first_sent_by_s) &&
      (!bounds.last_is_delay || first_sent_by_s + static_cast<double>(n - 1) * period < arrival_s);
  const double point_s = by_first ? first_sent_by_s : arrival_s;
  const double point_index = by_first ? index_ - static_cast<double>(n - 1) : index_;
  watch_for_loss(arrival_s, point_s - (by_first ? out[0] : out[n - 1]));
  if (by_first || bounds.last_is_delay) {
    fit(point_s, point_index, arrival_s);
    remember_least_delay(point_s, point_index, arrival_s);
  }
}

void SampleClock::watch_from(double arrival_s, bool after_held_read) {
  // Watch the lateness of the next two windows, from now: only what arrives after the loss
  // tells whether a frame went with it.
  loss_blocks_left_ = 4;
  loss_blocks_seen_ = 0;
  loss_after_held_read_ = after_held_read;
  block_min_s_ = previous_block_min_s_ = 1e300;
  block_start_s_ = arrival_s;
}

void SampleClock::remember_least_delay(double bound_s, double index, double now_s) {
  const double block_s = params_.envelope_s / static_cast<double>(kEnvelopeBlocks);
  if (!envelope_block_empty_ && now_s - envelope_block_start_s_ >= block_s) {
    envelope_[envelope_next_] = envelope_block_;
    envelope_next_ = (envelope_next_ + 1) % kEnvelopeBlocks;
    envelope_count_ = std::min(envelope_count_ + 1, kEnvelopeBlocks);
    envelope_block_empty_ = true;
    fit_envelope();
  }
  // Within a block the period is as good as constant: the least of arrival − T·index is its
  // least-delayed chunk.
  const double delay = bound_s - period_s_ * index;
  if (envelope_block_empty_ ||
      delay < envelope_block_.arrival_s - period_s_ * envelope_block_.index) {
    if (envelope_block_empty_) envelope_block_start_s_ = now_s;
    envelope_block_ = {index, bound_s};
    envelope_block_empty_ = false;
  }
}

void SampleClock::fit_envelope() {
  envelope_period_s_ = 0.0;
  if (envelope_count_ < kEnvelopeBlocksForPeriod) return;
  // Relative to one of the points, for precision.
  const EnvelopePoint origin = envelope_[0];
  std::array<EnvelopePoint, kEnvelopeBlocks> points{};
  double low_index = 0.0, high_index = 0.0;
  for (std::size_t b = 0; b < envelope_count_; ++b) {
    points[b] = {envelope_[b].index - origin.index, envelope_[b].arrival_s - origin.arrival_s};
    low_index = std::min(low_index, points[b].index);
    high_index = std::max(high_index, points[b].index);
  }
  // Least squares through the points, then again through those within two USB frames of the
  // line under them, until that set holds: the blocks in which a busy host read nothing
  // promptly lie above the others and drop out.
  std::array<bool, kEnvelopeBlocks> used;
  used.fill(true);
  double period_s = 0.0;
  for (int round = 0; round < kEnvelopeRounds; ++round) {
    double weight = 0.0, mean_index = 0.0, mean_arrival_s = 0.0;
    for (std::size_t b = 0; b < envelope_count_; ++b) {
      if (!used[b]) continue;
      weight += 1.0;
      mean_index += (points[b].index - mean_index) / weight;
      mean_arrival_s += (points[b].arrival_s - mean_arrival_s) / weight;
    }
    double index_var = 0.0, covariance = 0.0;
    for (std::size_t b = 0; b < envelope_count_; ++b) {
      if (!used[b]) continue;
      const double d_index = points[b].index - mean_index;
      index_var += d_index * d_index;
      covariance += d_index * (points[b].arrival_s - mean_arrival_s);
    }
    if (!(weight >= 3.0 && index_var > 0.0 && covariance > 0.0)) break;
    period_s = covariance / index_var;
    double under_s = 1e300;
    for (std::size_t b = 0; b < envelope_count_; ++b) {
      under_s = std::min(under_s, points[b].arrival_s - period_s * points[b].index);
    }
    bool changed = false;
    for (std::size_t b = 0; b < envelope_count_; ++b) {
      const bool near =
          points[b].arrival_s - period_s * points[b].index - under_s <= 2.0 * kUsbFrame_s;
      changed = changed || near != used[b];
      used[b] = near;
    }
    if (!changed) break;
  }
  if (!(period_s > 0.0)) return;
  // The fit over all arrivals is the better one while the delays keep one distribution (it has
  // every chunk, not one a block); when the two part by more than a USB frame across the memory,
  // the delays changed (a busy host reads promptly again) and only the least-delayed chunks
  // still tell the period.
  if (std::abs(period_s - arrival_period_s_) * (high_index - low_index) > kUsbFrame_s)
    envelope_period_s_ = period_s;
  set_period(envelope_period_s_ > 0.0 ? envelope_period_s_ : arrival_period_s_);
}

void SampleClock::set_period(double period_s) {
  // Once the fit is mature, the period moves no faster than a crystal's frequency does: a fit
  // pulled further (a host that held its reads up for seconds, an index that jumped) would run
  // the estimate off, and the skips that brings would pull the fit further still.
  if (fit_last_s_ - fit_start_s_ >= params_.tau_period_s && period_s_ > 0.0) {
    const double most = params_.period_drift_per_s * std::max(fit_last_s_ - period_set_s_, 0.0);
    period_s = std::clamp(period_s, period_s_ * (1.0 - most), period_s_ * (1.0 + most));
  }
  period_s_ = period_s;
  period_set_s_ = fit_last_s_;
}

double SampleClock::least_delay_offset_s(double step_s) const {
  if (envelope_block_empty_ || fit_last_s_ - fit_start_s_ < params_.envelope_after_s) {
    return 1e300;
  }
  // Each block's point seen with the period fitted now, which follows the crystal's drift.
  double least = envelope_block_.arrival_s - step_s * envelope_block_.index;
  for (std::size_t b = 0; b < envelope_count_; ++b) {
    least = std::min(least, envelope_[b].arrival_s - step_s * envelope_[b].index);
  }
  return least;
}

void SampleClock::watch_for_loss(double arrival_s, double lateness_s) {
  const bool settled = arrival_s - fit_start_s_ >= params_.settle_s;
  block_min_s_ = std::min(block_min_s_, lateness_s);
  if (arrival_s - block_start_s_ < 0.5 * params_.gap_window_s) return;
  const double window_min_s = std::min(block_min_s_, previous_block_min_s_);
  if (loss_blocks_left_ == 0) {
    // Every chunk of the window came late by this, so the estimate runs early of them: young,
    // or after a start the host was too busy to read promptly (the remembered line caps it).
    if (window_min_s < 1e299 && window_min_s > 0.0)
      raise_s_ = std::min(window_min_s, params_.max_delay_s);
    previous_block_min_s_ = block_min_s_ - raise_s_;
    block_min_s_ = 1e300;
    block_start_s_ = arrival_s;
    return;
  }
  ++loss_blocks_seen_;
  --loss_blocks_left_;
  // After a held-up read, its own delay is in the window: only a pause makes every chunk late
  // by more than half the delay that set the watch off.
  const double threshold_s =
      loss_after_held_read_ ? std::max(params_.gap_threshold * period_s_, 0.5 * params_.max_delay_s)
                            : params_.gap_threshold * period_s_;
  if (settled && loss_blocks_seen_ >= 2 && window_min_s > threshold_s) {
    // Every chunk of the window came late by at least this: the index is behind by as many
    // periods (frames lost with the bytes).
    skip_ = std::max(1.0, std::round(window_min_s / period_s_));
    counters_.missing_periods += static_cast<std::uint64_t>(skip_);
    loss_blocks_left_ = 0;
  }
  previous_block_min_s_ = block_min_s_;
  block_min_s_ = 1e300;
  block_start_s_ = arrival_s;
}

void SampleClock::fit(double bound_s, double index, double now_s) {
  if (weight_ == 0.0) {
    weight_ = 1.0;
    mean_index_ = index;
    mean_arrival_s_ = bound_s;
    fit_start_s_ = fit_last_s_ = block_start_s_ = now_s;
    return;
  }
  const double forget = std::exp(-std::max(now_s - fit_last_s_, 0.0) / params_.tau_period_s);
  fit_last_s_ = now_s;
  weight_ = forget * weight_ + 1.0;
  const double d_index = index - mean_index_;
  const double d_arrival_s = bound_s - mean_arrival_s_;
  mean_index_ += d_index / weight_;
  mean_arrival_s_ += d_arrival_s / weight_;
  index_var_ = forget * index_var_ + d_index * (index - mean_index_);
  covariance_ = forget * covariance_ + d_index * (bound_s - mean_arrival_s_);
  arrival_var_ = forget * arrival_var_ + d_arrival_s * (bound_s - mean_arrival_s_);
  if (weight_ >= 3.0 && index_var_ > 0.0 && covariance_ > 0.0) {
    const double period_s = arrival_period_s_ = covariance_ / index_var_;
    if (!(envelope_period_s_ > 0.0)) set_period(period_s);
    // Standard error of the slope: the residuals' variance over the spread of the indices.
    const double residual_var = std::max(0.0, arrival_var_ - covariance_ * period_s);
    const double se = std::sqrt(residual_var / ((weight_ - 2.0) * index_var_));
    creep_ = std::clamp(3.0 * se / period_s, params_.creep, kMostCreep);
  }
}

}  // namespace imutrack
