// A log's time column is often the logger's, not the sensor's: a host that stamps each row when it
// reads it, rounds the stamp (to 10 ms, in one public dataset), or stalls and then stamps a burst
// of rows at once. Underneath, the sensor sampled at a regular rate: row k was taken at
// τ_k = τ_0 + T·n_k, where n_k, its frame number, also counts the frames lost before it.
// RegularClockFit finds that clock in the column itself and re-times the rows onto it. It is
// offline: each row waits until the rows a few seconds after it are known.
//
// - The period T: the median, over a block's rows, of the slope across half the block,
//   (t_{j+M} − t_j) / (n_{j+M} − n_j). Rounding errors shrink by M; the few pairs that a stall or
//   a gap spans do not move a median.
// - A lost frame makes every later row a period later, for good. A stall makes rows late for a
//   moment, then a burst catches up. So at a step longer than 1.5 T, the median residual over
//   the second after the step is compared with the second before. When it is more than T/2
//   later, that is a gap of round(·/T) frames, and it stays a gap for the tracker. A stall
//   shorter than half a second cannot move those medians.
// - The clock's phase: each block of kBlockS is a knot, its middle frame n* at
//   c = median(t_j − T (n_j − n*)). The rows get the times of the line through consecutive knots.
//
// The base says what is used:
// - regular re-times every row.
// - automatic re-times the rows between two knots where they show what a logger does: a burst
//   (steps under a quarter period: a repeated time, or the rows a stalled host stamped at once),
//   or times rounded to a step of a tenth of a period or more and that far off the clock. It
//   keeps the column's own times elsewhere, irregular ones too: a device's clock may really
//   sample unevenly, and re-timing would add only the fit's error.
// - as_given passes the rows through.
// Rows with a non-finite time pass through as they are (the tracker refuses them).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "imutrack/logs/fifo_buffer.hpp"
#include "imutrack/tracker/imu_sample.hpp"

namespace imutrack {

enum class TimeBase { automatic, as_given, regular };

/// "auto", "as-given", "regular" (the command line's words).
const char* time_base_name(TimeBase base);
std::optional<TimeBase> parse_time_base(std::string_view name);

/// What the fit found in a time column, over the whole log.
struct TimeColumnFindings {
  std::uint64_t rows = 0;
  std::uint64_t retimed_rows = 0;
  std::uint64_t repeated_times = 0;  ///< rows whose time is not after the previous row's
  /// rows more than a tenth of a period (kKeepTolerance) off the fitted clock
  std::uint64_t off_clock_rows = 0;
  /// runs of rows late of the clock by more than a period (and half the column's step)
  std::uint64_t stalls = 0;
  std::uint64_t gaps = 0;  ///< steps across which frames were lost (kept as gaps)
  std::uint64_t frames_lost = 0;
  /// The coarsest step of the column among the re-timed rows, s: every time there a multiple of
  /// it. 0: finer than 1 µs, or nothing re-timed.
  double resolution_s = 0;
  double rate_hz = 0;  ///< the fitted clock's mean rate (0: fewer than two timed rows)
};

/// One line for the replay's summary: what was found and done ("time column rounded to 10 ms,
/// 14 stalls: fitted a 90.10 Hz clock, re-timed 9000 of 9020 rows"); empty when nothing was
/// re-timed.
std::string describe(const TimeColumnFindings& findings);

class RegularClockFit {
 public:
  /// A knot's span, s: long next to a stall (tenths of a second), short next to the drift of a
  /// crystal's rate (ppm over minutes).
  static constexpr double kBlockS = 2.0;
  /// Each side of a step tested for a lost frame, s: a stall of half a second is still under
  /// half of it.
  static constexpr double kGapWindowS = 1.0;
  /// Fewest rows in a block or a window, whatever the rate.
  static constexpr std::size_t kMinRows = 16;
  /// How far from the clock a time rounded to a coarse step may lie and still be kept
  /// (automatic), and the finest step that counts as coarse, in periods.
  static constexpr double kKeepTolerance = 0.1;
  /// Steps shorter than this, in periods, are a burst (automatic re-times them): a sensor whose
  /// clock runs unevenly still takes its samples far further apart.
  static constexpr double kBurstStep = 0.25;

  explicit RegularClockFit(TimeBase base) : base_(base) {}

  void push(const ImuSample& sample);
  /// The next row whose time is final, if there is one (all of them once finish() was called).
  bool pop(ImuSample& out);
  /// The log ended: every held row may be popped.
  void finish();
  bool finished() const { return finished_; }
  const TimeColumnFindings& findings() const { return findings_; }

 private:
  struct Row {
    ImuSample sample;        ///< its time final once timed
    double given_s = 0;      ///< the column's time
    std::int64_t frame = 0;  ///< n_k, once numbered
  };
  struct Knot {
    double frame = 0;  ///< n*, the block's middle frame
    double t_s = 0;    ///< c, the clock's time there
    double period_s = 0;
  };
  static Knot shifted(const Knot& knot, double frames);
  static double median(std::vector<double>& values);
  double centre(std::vector<double>& values) const;
  double given(std::size_t i) const { return held_[i].given_s; }
  bool timed(std::size_t i) const;
  std::size_t rows_within(std::size_t begin, double span_s, std::size_t min_rows) const;
  void advance();
  double initial_period() const;
  void number_rows();
  std::int64_t frames_lost_at(std::size_t i) const;
  std::optional<Knot> knot_of(std::size_t begin, std::size_t end) const;
  void time_span(const std::optional<Knot>& until, const Knot& a, const Knot& b);
  template <typename Clock>
  bool shows_the_logger(std::size_t end, const Clock& clock, double period_s) const;
  void keep_given(std::size_t end);
  void note_row(const Row& row, double final_s);

  TimeBase base_;
  bool finished_ = false;
  FifoBuffer<Row> held_;
  std::size_t numbered_ = 0;     ///< held_[0, numbered_) have their frame number
  std::size_t final_ = 0;        ///< held_[0, final_) have their final time
  std::size_t block_begin_ = 0;  ///< the first row of the next knot's block
  double period_s_ = 0;          ///< the latest fitted period (0 until the first)
  bool any_numbered_ = false;
  std::int64_t previous_frame_ = 0;
  std::optional<Knot> previous_knot_, last_knot_;
  mutable std::vector<double> scratch_, deviations_;
  TimeColumnFindings findings_;
  // For the findings, of the rows timed so far.
  double previous_given_s_ = 0, first_final_s_ = 0;
  std::int64_t first_frame_ = 0;
  bool any_out_ = false, in_stall_ = false;
};

}  // namespace imutrack
