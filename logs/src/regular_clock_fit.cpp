#include "imutrack/logs/regular_clock_fit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace imutrack {

const char* time_base_name(TimeBase base) {
  switch (base) {
    case TimeBase::automatic:
      return "auto";
    case TimeBase::as_given:
      return "as-given";
    case TimeBase::regular:
      return "regular";
  }
  return "?";
}

std::optional<TimeBase> parse_time_base(std::string_view name) {
  for (const TimeBase b : {TimeBase::automatic, TimeBase::as_given, TimeBase::regular}) {
    if (name == time_base_name(b)) return b;
  }
  return std::nullopt;
}

namespace {

// The coarsest of the usual steps that `t` is a multiple of, s (0: none down to 1 µs).
double step_of(double t_s) {
  static constexpr double kSteps[] = {1, 0.1, 0.05, 0.01, 0.005, 0.002, 0.001, 1e-4, 1e-5, 1e-6};
  for (const double q : kSteps) {
    const double n = t_s / q;
    if (std::abs(n - std::round(n)) < 1e-3) return q;
  }
  return 0;
}

std::string duration_text(double s) {
  char text[32];
  if (s >= 1) {
    std::snprintf(text, sizeof text, "%g s", s);
  } else if (s >= 1e-3) {
    std::snprintf(text, sizeof text, "%g ms", s * 1e3);
  } else {
    std::snprintf(text, sizeof text, "%g µs", s * 1e6);
  }
  return text;
}

std::string count_text(std::uint64_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

}  // namespace

std::string describe(const TimeColumnFindings& f) {
  if (f.retimed_rows == 0) return {};
  std::string found = "time column";
  std::vector<std::string> what;
  if (f.resolution_s > 0 && f.rate_hz > 0 &&
      f.resolution_s * f.rate_hz > RegularClockFit::kKeepTolerance)
    what.push_back("rounded to " + duration_text(f.resolution_s));
  if (f.repeated_times)
    what.push_back(count_text(f.repeated_times, "repeated time", "repeated times"));
  if (f.stalls) what.push_back(count_text(f.stalls, "stall", "stalls"));
  if (what.empty() && f.off_clock_rows) what.push_back("jittered");
  for (std::size_t i = 0; i < what.size(); ++i) found += (i ? ", " : " ") + what[i];
  char clock[160];
  std::snprintf(clock, sizeof clock, ": fitted a %.2f Hz clock, re-timed %llu of %llu rows",
                f.rate_hz, static_cast<unsigned long long>(f.retimed_rows),
                static_cast<unsigned long long>(f.rows));
  found += clock;
  if (f.gaps) {
    found += "; " + count_text(f.gaps, "gap", "gaps") + " (" +
             count_text(f.frames_lost, "frame", "frames") + " lost) kept";
  }
  return found;
}

bool RegularClockFit::timed(std::size_t i) const {
  return std::isfinite(given(i));
}

void RegularClockFit::push(const ImuSample& sample) {
  held_.push_back(Row{sample, sample.t_s, 0});
  // The work is done a few hundred rows at a time: each step scans a block.
  if (base_ != TimeBase::as_given && held_.size() % 256 == 0) advance();
}

void RegularClockFit::finish() {
  finished_ = true;
  advance();
}

bool RegularClockFit::pop(ImuSample& out) {
  if (base_ == TimeBase::as_given) {
    if (held_.empty()) return false;
    out = held_.front().sample;
    held_.pop_front();
    return true;
  }
  // Rows stay while a later gap test may look back at them (kGapWindowS before the next row to
  // number), unless the log has ended.
  if (final_ == 0) return false;
  if (!finished_ && !(numbered_ > kMinRows && numbered_ < held_.size() &&
                      given(numbered_) - given(1) > kGapWindowS)) {
    return false;
  }
  out = held_.front().sample;
  held_.pop_front();
  --final_;
  --numbered_;
  --block_begin_;
  return true;
}

// The index one past the first `min_rows` rows from `begin` whose times span at least span_s, or
// held_.size() + 1 when the rows held do not reach that far.
std::size_t RegularClockFit::rows_within(std::size_t begin, double span_s,
                                         std::size_t min_rows) const {
  if (begin >= held_.size()) return held_.size() + 1;
  const double start = given(begin);
  std::size_t end = begin + min_rows;
  while (end <= held_.size() && !(given(end - 1) - start >= span_s)) ++end;
  return end;
}

// Knots are made as their blocks fill; the rows between two knots are timed on the line through
// them, and those before the second knot and after the last on the line through the first two
// and the last two (one knot alone: its own period).
void RegularClockFit::advance() {
  if (period_s_ == 0) period_s_ = initial_period();
  number_rows();
  for (;;) {
    const std::size_t end = rows_within(block_begin_, kBlockS, kMinRows);
    if (end > numbered_) break;  // a short last block: the rows after the last knot
    if (const std::optional<Knot> knot = knot_of(block_begin_, end)) {
      if (last_knot_) time_span(*knot, *last_knot_, *knot);
      previous_knot_ = last_knot_;
      last_knot_ = knot;
      period_s_ = knot->period_s;
    }
    block_begin_ = end;
  }
  if (!finished_) return;
  if (!last_knot_ && numbered_ - final_ >= kMinRows) last_knot_ = knot_of(final_, numbered_);
  if (last_knot_) {
    const Knot before = previous_knot_ ? *previous_knot_ : shifted(*last_knot_, -1);
    time_span(std::nullopt, before, *last_knot_);
  } else {
    keep_given(held_.size());  // too few rows for a clock: no better than the column
  }
}

RegularClockFit::Knot RegularClockFit::shifted(const Knot& k, double frames) {
  return Knot{k.frame + frames, k.t_s + frames * k.period_s, k.period_s};
}

double RegularClockFit::median(std::vector<double>& values) {
  if (values.empty()) return std::nan("");
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

// The median, refined to the mean of the values within three robust standard deviations of it
// (1.4826 MAD): a median of readings rounded to q scatters by a good part of q/2 where a stall
// puts a tenth of them on one side, the mean of the rest by far less.
double RegularClockFit::centre(std::vector<double>& values) const {
  const double m = median(values);
  if (!std::isfinite(m)) return m;
  std::vector<double>& deviations = deviations_;
  deviations.clear();
  for (const double v : values) deviations.push_back(std::abs(v - m));
  const double spread = 3 * 1.4826 * median(deviations);
  double sum = 0;
  std::size_t n = 0;
  for (const double v : values) {
    if (std::abs(v - m) <= spread) {
      sum += v;
      ++n;
    }
  }
  return n > 0 ? sum / static_cast<double>(n) : m;
}

// The first block's median slope over half of it, by row (no frame is known lost yet).
double RegularClockFit::initial_period() const {
  std::size_t end = rows_within(0, kBlockS, kMinRows);
  if (end > held_.size()) {
    if (!finished_) return 0;
    end = held_.size();
  }
  const std::size_t m = std::max<std::size_t>(1, end / 2);
  scratch_.clear();
  for (std::size_t j = 0; j + m < end; ++j) {
    if (timed(j) && timed(j + m))
      scratch_.push_back((given(j + m) - given(j)) / static_cast<double>(m));
  }
  const double period = median(scratch_);
  return period > 0 ? period : 0;
}

// Frame numbers for the rows that have kGapWindowS of rows after them (all, at the end).
void RegularClockFit::number_rows() {
  while (numbered_ < held_.size()) {
    if (!finished_ && !(held_.size() - numbered_ > kMinRows &&
                        given(held_.size() - 1) - given(numbered_) > kGapWindowS)) {
      return;
    }
    Row& row = held_[numbered_];
    if (!any_numbered_) {
      row.frame = 0;
      any_numbered_ = true;
    } else {
      const std::int64_t lost = numbered_ > 0 ? frames_lost_at(numbered_) : 0;
      row.frame = previous_frame_ + 1 + lost;
      if (lost > 0) {
        ++findings_.gaps;
        findings_.frames_lost += static_cast<std::uint64_t>(lost);
      }
    }
    previous_frame_ = row.frame;
    ++numbered_;
  }
}

// Frames lost between row i−1 and row i: after a step longer than 1.5 T, the median residual of
// the rows in the kGapWindowS after it against the one before, taking no frame lost; what the
// rows after are later by, in whole periods.
std::int64_t RegularClockFit::frames_lost_at(std::size_t i) const {
  const double period = period_s_;
  if (!(period > 0) || !timed(i) || !timed(i - 1) || !(given(i) - given(i - 1) > 1.5 * period))
    return 0;
  const double origin = given(i - 1);
  // Near the log's start, a window that does not yet span half its length may be all one stall.
  if (!(i > 1 && origin - given(0) >= 0.5 * kGapWindowS)) return 0;
  const auto previous = static_cast<double>(held_[i - 1].frame);
  scratch_.clear();
  for (std::size_t j = i; j-- > 0 && (origin - given(j) < kGapWindowS || i - j <= kMinRows);) {
    if (timed(j)) {
      scratch_.push_back(given(j) - origin -
                         period * (static_cast<double>(held_[j].frame) - previous));
    }
  }
  const double before = median(scratch_);
  scratch_.clear();
  std::size_t j = i;
  for (; j < held_.size() && (given(j) - given(i) < kGapWindowS || j - i < kMinRows); ++j) {
    if (timed(j)) scratch_.push_back(given(j) - origin - period * static_cast<double>(j - i + 1));
  }
  if (!(given(j - 1) - given(i) >= 0.5 * kGapWindowS)) return 0;  // the same at the end
  const double later_by = median(scratch_) - before;
  if (!(later_by > 0.5 * period)) return 0;
  // The window after a row shortly before the loss is later too: the loss is at the first row
  // that is itself late by all but half a period of it (a stall just after it, later still).
  const std::int64_t frames = std::llround(later_by / period);
  const double own = given(i) - origin - period;
  return own - before < (static_cast<double>(frames) - 0.5) * period ? 0 : frames;
}

// The knot of the numbered rows [begin, end): the median slope across half the block, and the
// times less that clock at the middle row's frame, their outliers dropped (centre()).
std::optional<RegularClockFit::Knot> RegularClockFit::knot_of(std::size_t begin,
                                                              std::size_t end) const {
  const std::size_t n = end - begin;
  if (n < 2) return std::nullopt;
  const std::size_t m = std::max<std::size_t>(1, n / 2);
  scratch_.clear();
  for (std::size_t j = begin; j + m < end; ++j) {
    if (timed(j) && timed(j + m)) {
      scratch_.push_back((given(j + m) - given(j)) /
                         static_cast<double>(held_[j + m].frame - held_[j].frame));
    }
  }
  double period = median(scratch_);
  if (!(period > 0)) period = period_s_;
  if (!(period > 0)) return std::nullopt;
  const auto middle = static_cast<double>(held_[begin + n / 2].frame);
  scratch_.clear();
  for (std::size_t j = begin; j < end; ++j) {
    if (timed(j))
      scratch_.push_back(given(j) - period * (static_cast<double>(held_[j].frame) - middle));
  }
  const double at_middle = centre(scratch_);
  if (!std::isfinite(at_middle)) return std::nullopt;
  return Knot{middle, at_middle, period};
}

// The rows from final_ up to the knot `until` (all, without one) timed on the line through a and
// b; automatic keeps the column's times unless they show a logger's work.
void RegularClockFit::time_span(const std::optional<Knot>& until, const Knot& a, const Knot& b) {
  std::size_t end = final_;
  while (end < numbered_ && (!until || static_cast<double>(held_[end].frame) < until->frame)) ++end;
  double slope = (b.t_s - a.t_s) / (b.frame - a.frame);
  if (!(slope > 0)) slope = b.period_s;
  const auto clock = [&](std::size_t i) {
    return a.t_s + slope * (static_cast<double>(held_[i].frame) - a.frame);
  };
  const bool keep = base_ == TimeBase::automatic && !shows_the_logger(end, clock, slope);
  for (std::size_t i = final_; i < end; ++i) {
    const double t = timed(i) && !keep ? clock(i) : given(i);
    note_row(held_[i], t);
    held_[i].sample.t_s = t;
  }
  final_ = end;
}

// What a logger does to a sensor's clock, and a sensor's own irregular clock does not, in the rows
// [final_, end): a burst (a step shorter than a quarter period: the rows a stalled host stamped
// at once, or one time repeated), or times off the clock by more than a tenth of a period that
// are all multiples of a step at least that long.
template <typename Clock>
bool RegularClockFit::shows_the_logger(std::size_t end, const Clock& clock, double period_s) const {
  const double tolerance_s = kKeepTolerance * period_s;
  double previous = any_out_ ? previous_given_s_ : -INFINITY;
  double resolution = INFINITY;
  bool off_clock = false;
  for (std::size_t i = final_; i < end; ++i) {
    if (!timed(i)) continue;
    if (given(i) - previous < kBurstStep * period_s) return true;
    previous = given(i);
    if (std::abs(given(i) - clock(i)) > tolerance_s) {
      off_clock = true;
      if (resolution >= tolerance_s) resolution = std::min(resolution, step_of(given(i)));
    }
  }
  return off_clock && resolution >= tolerance_s;
}

void RegularClockFit::keep_given(std::size_t end) {
  for (std::size_t i = final_; i < end; ++i) note_row(held_[i], given(i));
  final_ = end;
}

// The findings, row by row, as each gets its final time.
void RegularClockFit::note_row(const Row& row, double final_s) {
  const double given_s = row.given_s;
  ++findings_.rows;
  if (!std::isfinite(given_s)) return;
  if (any_out_ && !(given_s > previous_given_s_)) ++findings_.repeated_times;
  if (std::abs(given_s - final_s) > RegularClockFit::kKeepTolerance * period_s_)
    ++findings_.off_clock_rows;
  if (final_s != given_s) {
    ++findings_.retimed_rows;
    const double step = step_of(given_s);
    double& resolution = findings_.resolution_s;
    resolution = findings_.retimed_rows == 1 ? step : std::min(resolution, step);
  }
  // A stall: late by more than a period beyond what rounding to the column's step explains.
  const double rounding_s = findings_.retimed_rows > 0 ? 0.5 * findings_.resolution_s : 0.0;
  const bool late = period_s_ > 0 && given_s - final_s > period_s_ + rounding_s;
  if (late && !in_stall_) ++findings_.stalls;
  in_stall_ = late;
  if (!any_out_) {
    first_final_s_ = final_s;
    first_frame_ = row.frame;
  } else if (final_s > first_final_s_) {
    findings_.rate_hz = static_cast<double>(row.frame - first_frame_) / (final_s - first_final_s_);
  }
  previous_given_s_ = given_s;
  any_out_ = true;
}

}  // namespace imutrack
