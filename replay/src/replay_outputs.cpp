#include "replay_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "imutrack/logs/csv_numbers.hpp"
#include "imutrack/logs/option_error.hpp"
#include "imutrack/logs/output_file.hpp"
#include "imutrack/tracker/euler_angles.hpp"

namespace imutrack {

namespace {

// "walk.csv (9d): RMS error total 1.696°, heading 1.344°, inclination 1.034° over 33617 rows".
// The drift correction's flags a mode can raise: none with the gyro alone, no field's in 6D.
std::uint32_t drift_flags_of(TrackingMode mode) {
  switch (mode) {
    case TrackingMode::gyro:
      return 0;
    case TrackingMode::six_d:
      return kStatusAtRest | kStatusAccelRejected;
    default:
      return kStatusAtRest | kStatusAccelRejected | kStatusMagRejected;
  }
}

std::string plot_title(const ReplayOptions& options, const ReplayReport& report) {
  const std::size_t slash = options.log_path.find_last_of('/');
  std::string title =
      (slash == std::string::npos ? options.log_path : options.log_path.substr(slash + 1)) + " (" +
      tracking_mode_name(report.mode) + (options.offline ? ", offline" : "") + ")\n";
  if (!report.score) return title + "orientation and gyro bias";
  const RmsErrorAccumulator& rms = report.score->rms;
  char figures[160];
  std::snprintf(figures, sizeof figures,
                "RMS error total %.3f deg, heading %.3f deg, inclination %.3f deg over %llu rows",
                rms.total_deg(), rms.heading_deg(), rms.inclination_deg(),
                static_cast<unsigned long long>(rms.count()));
  return title + figures;
}

// --rate: a grid finer than the log's own rate only interpolates, and one far finer fills a disk
// (1 GHz over an hour of log is a petabyte): it may hold this many rows per sample of the log,
// on average over what has been read, after the first kRowsBeforeTheRateBound rows.
constexpr std::uint64_t kMostRowsPerSample = 10;
constexpr std::uint64_t kRowsBeforeTheRateBound = 10000;

std::string rate_beyond_bound(const ReplayOptions& options, const ReplayReport& report, double t_s,
                              std::uint64_t samples) {
  const double own_rate_hz =
      static_cast<double>(samples - 1) / std::max(t_s - report.first_t_s, 1e-9);
  return format_shortest(options.rate_hz) + " Hz is more than " +
         std::to_string(kMostRowsPerSample) + " times the log's own rate (about " +
         format_shortest(std::round(own_rate_hz)) + " Hz so far): at most " +
         format_shortest(static_cast<double>(kMostRowsPerSample) * std::round(own_rate_hz)) +
         " Hz for this log";
}

}  // namespace

ReplayOutputs::ReplayOutputs(const ReplayOptions& options, ReplayReport& report,
                             std::unique_ptr<TruthScorer> scorer,
                             std::unique_ptr<QueryTimesReader> queries)
    : options_(options),
      report_(report),
      scorer_(std::move(scorer)),
      queries_(std::move(queries)),
      gridded_(options.rate_hz > 0) {
  if (!options.output_path.empty() && options.format == OrientationFormat::mcap) {
    mcap_ = std::make_unique<bags::McapEstimateWriter>(
        OutputFile(options.output_path, OutputMode::replace), report.utc_start_ns.value_or(0),
        readings_can_be_read(options) ? bags::McapEstimateWriter::Readings::written
                                      : bags::McapEstimateWriter::Readings::left_out);
  } else if (!options.output_path.empty()) {
    writer_ =
        std::make_unique<OrientationWriter>(options.output_path, options.format, options.euler);
  }
  if (scorer_ && !options.truth_output_path.empty()) {
    truth_out_ = std::make_unique<TruthWriter>(options.truth_output_path, options.format);
    scorer_->truth_into(truth_out_.get());
  }
  if (!options.svg_path.empty()) {
    plot_ = std::make_unique<ReplayPlot>(scorer_ ? ReplayPlot::Kind::error
                                                 : ReplayPlot::Kind::attitude);
    if (scorer_) scorer_->plot_into(plot_.get());
  }
  query_pending_ = queries_ && queries_->next(query_t_);
}

void ReplayOutputs::start(const Estimate& e, TrackingMode mode) {
  report_.first_t_s = e.t_s;
  report_.initial_orientation = e.q;
  report_.mode = mode;
  if (scorer_) report_.alignment = scorer_->resolve_alignment(mode);
  if (plot_) {
    plot_->set_possible_flags(drift_flags_of(mode));
    plot_->set_time_origin(e.t_s);
  }
  first_ = false;
  if (gridded_) {
    // The first multiple of 1/rate_hz at or after the first estimate.
    grid_k_ = static_cast<std::int64_t>(std::ceil(e.t_s * options_.rate_hz));
    if (grid_time(grid_k_) < e.t_s) ++grid_k_;  // ceil's rounding
    query_t_ = grid_time(grid_k_);
    query_pending_ = true;
  }
}

void ReplayOutputs::plot_attitude(const Estimate& e) {
  constexpr double deg = 180.0 / std::numbers::pi;
  const EulerAngles<double> a = euler_angles_zyx(e.q);
  plot_->add(e.t_s,
             {a.roll_rad * deg, a.pitch_rad * deg, a.yaw_rad * deg, e.bias_rad_s.x() * deg,
              e.bias_rad_s.y() * deg, e.bias_rad_s.z() * deg},
             e.status);
}

void ReplayOutputs::write_rows(const Estimate& e) {
  if (gridded_) {
    while (query_pending_ && query_t_ <= resampler_.newest_t()) {
      if (report_.rows_written >= kMostRowsPerSample * consumed_ + kRowsBeforeTheRateBound) {
        throw OptionError("rate_hz", rate_beyond_bound(options_, report_, e.t_s, consumed_));
      }
      write_estimate(resampler_.at(query_t_));
      ++report_.rows_written;
      query_t_ = grid_time(++grid_k_);
    }
  } else if (queries_) {
    while (query_pending_ && query_t_ <= resampler_.newest_t()) {
      write_estimate(resampler_.at(query_t_));
      ++report_.rows_written;
      query_pending_ = queries_->next(query_t_);
    }
  } else if (writer_ || mcap_) {
    write_estimate(e);
    ++report_.rows_written;
  }
}

void ReplayOutputs::write_estimate(const Estimate& e) {
  if (writer_) writer_->write(e);
  if (mcap_) mcap_->write(e);
}

void ReplayOutputs::consume(const Estimate& e, TrackingMode mode, const ImuSample* reading) {
  if (reading && mcap_) mcap_->write_reading(*reading);
  if (e.status & kStatusRejected) return;
  if (first_) start(e, mode);
  resampler_.push(e);
  if (scorer_) scorer_->drain(resampler_);
  if (plot_ && !scorer_) plot_attitude(e);
  ++consumed_;
  write_rows(e);
}

void ReplayOutputs::finish() {
  // Query times after the last estimate cannot be interpolated; they are still answered, so the
  // output has one row per query. (The grid of --rate ends at the last estimate.)
  while (query_pending_ && !gridded_) {
    write_estimate(EstimateResampler::out_of_range(query_t_));
    ++report_.rows_written;
    query_pending_ = queries_->next(query_t_);
  }
  // A run that integrated nothing has no answer to write: its outputs are abandoned (what was
  // at their paths stays), and the caller says why (why_nothing_integrated).
  const bool answered = why_nothing_integrated(options_, report_).empty();
  if (writer_ && answered) writer_->close();
  if (mcap_ && answered) mcap_->close();
  if (truth_out_ && answered) truth_out_->close();
  if (scorer_) report_.score = scorer_->take();
  if (plot_ && answered)
    write_file_replacing(options_.svg_path, plot_->svg(plot_title(options_, report_)));
}

}  // namespace imutrack
