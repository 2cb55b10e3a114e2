#include "imutrack/replay/replay.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <numbers>

#include "imutrack/drivers/serial/raw_capture.hpp"
#include "imutrack/drivers/timing/decoded_sample_source.hpp"
#include "imutrack/logs/csv_numbers.hpp"
#include "imutrack/logs/io_error.hpp"
#include "imutrack/logs/movement_segments.hpp"
#include "imutrack/logs/option_error.hpp"
#include "imutrack/logs/orientation_writer.hpp"
#include "imutrack/logs/output_file.hpp"
#include "imutrack/logs/output_paths.hpp"
#include "imutrack/logs/query_times_reader.hpp"
#include "imutrack/logs/sample_log_reader.hpp"
#include "imutrack/logs/truth_log_reader.hpp"
#include "imutrack/logs/truth_writer.hpp"
#include "imutrack/replay/prefetching_sample_source.hpp"
#include "imutrack/replay/replay_plot.hpp"
#include "imutrack/tracker/estimate_resampler.hpp"
#include "imutrack/tracker/euler_angles.hpp"
#include "imutrack/tracker/forward_backward_smoother.hpp"

namespace imutrack {

namespace {

RestBiasAccumulator mean_gyro_over_window(const ReplayOptions& options, TimeWindow window) {
  const auto samples = open_samples(options);
  RestBiasAccumulator rest(window);
  ImuSample sample;
  while (!rest.past_window() && samples->next(sample)) rest.add(sample);
  if (rest.count() == 0) {
    throw OptionError("bias_window", "no sample of " + options.log_path + " lies in " +
                                         std::to_string(window.begin_s) + ":" +
                                         std::to_string(window.end_s) + " s");
  }
  return rest;
}

Eigen::Quaterniond first_valid_truth(const std::string& truth_path) {
  TruthLogReader truth(truth_path);
  TruthSample row;
  while (truth.next(row)) {
    if (row.valid) return row.q;
  }
  throw IoError::in_file(truth_path, "no valid (non-nan) row in the truth log to start from");
}

// Scores estimates against a truth log read alongside them: each truth row is compared with the
// estimate resampled at its time.
class TruthScorer {
 public:
  TruthScorer(const std::string& truth_path, const std::string& segments_path,
              ScoreAlignment alignment)
      : truth_(truth_path), alignment_(alignment) {
    if (!segments_path.empty()) segments_ = read_movement_segments(segments_path);
    score_.segments = segments_.size();
    advance();
  }

  /// Scores every truth row the resampler can now answer.
  void drain(const EstimateResampler& estimates) {
    while (pending_ && row_.t_s <= estimates.newest_t()) {
      if (row_.valid && in_segments(row_.t_s)) score(estimates.at(row_.t_s));
      advance();
    }
  }

  ReplayScore take() { return score_; }
  /// Each scored row's error also goes to plot (may be null).
  void plot_into(ReplayPlot* plot) { plot_ = plot; }
  /// Each scored truth row, in the estimates' world frame, also goes to truth_out (may be null).
  void truth_into(TruthWriter* truth_out) { truth_out_ = truth_out; }

  /// Resolves an automatic alignment once the tracker's mode is known (before the first score).
  ScoreAlignment resolve_alignment(TrackingMode mode) {
    if (alignment_ == ScoreAlignment::automatic) {
      alignment_ =
          mode == TrackingMode::nine_d ? ScoreAlignment::none : ScoreAlignment::first_scored_row;
    }
    return alignment_;
  }

 private:
  void advance() {
    pending_ = truth_.next(row_);
    if (pending_) {
      ++score_.truth_rows;
      if (row_.valid) ++score_.truth_valid_rows;
    }
  }

  bool in_segments(double t) const {
    if (segments_.empty()) return true;
    for (const auto& s : segments_) {
      if (s.contains(t)) return true;
    }
    return false;
  }

  void score(const Estimate& e) {
    if (e.status & kStatusOutOfRange) return;
    if (!score_.aligned_at_s) {
      score_.aligned_at_s = row_.t_s;
      // World-frame rotation that takes the estimate onto the truth: truth = A ⊗ estimate.
      if (alignment_ == ScoreAlignment::first_scored_row) {
        score_.world_alignment = (row_.q * e.q.conjugate()).normalized();
      }
    }
    const OrientationError error = orientation_error(score_.world_alignment * e.q, row_.q);
    score_.rms.add(error);
    // truth = A ⊗ estimate, so the truth in the estimates' frame is A⁻¹ ⊗ truth.
    if (truth_out_) truth_out_->write(row_.t_s, score_.world_alignment.conjugate() * row_.q);
    if (plot_) {
      constexpr double deg = 180.0 / std::numbers::pi;
      plot_->add(
          row_.t_s,
          {error.total_rad * deg, error.heading_rad * deg, error.inclination_rad * deg, 0, 0, 0},
          e.status);
    }
    score_.at_rest_rows += (e.status & kStatusAtRest) != 0;
    score_.accel_rejected_rows += (e.status & kStatusAccelRejected) != 0;
    score_.mag_rejected_rows += (e.status & kStatusMagRejected) != 0;
  }

  TruthLogReader truth_;
  std::vector<TimeSegment> segments_;
  ScoreAlignment alignment_;
  TruthSample row_;
  bool pending_ = false;
  ReplayScore score_;
  ReplayPlot* plot_ = nullptr;
  TruthWriter* truth_out_ = nullptr;
};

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

// A mode asked for explicitly needs the readings it corrects with.
void check_mode_has_readings(const ReplayOptions& options, const ImuSample& first) {
  const TrackingMode mode = options.tracker.mode;
  if ((mode == TrackingMode::six_d || mode == TrackingMode::nine_d) && !first.accel_m_s2) {
    throw OptionError("tracker.mode", std::string(tracking_mode_name(mode)) + ": " +
                                          options.log_path + " has no accelerometer (ax,ay,az)");
  }
  if (mode == TrackingMode::nine_d && !first.mag_uT) {
    throw OptionError("tracker.mode",
                      "9d: " + options.log_path + " has no magnetometer (mx,my,mz)");
  }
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

std::unique_ptr<SampleSource> open_samples(const ReplayOptions& options) {
  if (options.protocol.empty()) {
    if (options.columns.empty()) return std::make_unique<SampleLogReader>(options.log_path);
    ColumnLayout columns;
    try {
      columns = parse_column_layout(options.columns);
    } catch (const std::invalid_argument& e) {
      throw OptionError("columns", e.what());
    }
    return std::make_unique<SampleLogReader>(options.log_path, &columns);
  }
  std::unique_ptr<Decoder> decoder;
  try {
    decoder = make_decoder(options.protocol, options.protocol_options);
  } catch (const std::invalid_argument& e) {
    throw OptionError("protocol_options", e.what());
  }
  if (!decoder) throw OptionError("protocol", "unknown protocol \"" + options.protocol + "\"");
  auto bytes = std::make_unique<FileByteSource>(options.log_path);
  const bool timed = bytes->has_receive_times();
  const double line_rate_baud = bytes->line_rate_baud();
  auto source = std::make_unique<DecodedSampleSource>(std::move(bytes), std::move(decoder), timed);
  source->set_line_rate(line_rate_baud);
  return source;
}

ReplayReport run_replay(const ReplayOptions& options, const ReplayProgress& progress) {
  validate(options);
  ReplayReport report;
  TrackerParams params = options.tracker;
  if (options.bias_window) {
    const RestBiasAccumulator rest = mean_gyro_over_window(options, *options.bias_window);
    params.gyro_bias_rad_s = rest.mean_rad_s();
    report.bias_window_samples = rest.count();
    report.bias_window_stddev_rad_s = rest.stddev_rad_s();
  }
  if (options.init_from_truth) params.initial_orientation = first_valid_truth(options.truth_path);

  // Inputs first, so that a missing or malformed input never truncates an existing output file.
  std::unique_ptr<SampleSource> reader = open_samples(options);
  if (options.read_ahead) reader = std::make_unique<PrefetchingSampleSource>(std::move(reader));
  std::unique_ptr<TruthScorer> scorer;
  if (!options.truth_path.empty()) {
    scorer =
        std::make_unique<TruthScorer>(options.truth_path, options.segments_path, options.alignment);
  }
  std::unique_ptr<QueryTimesReader> queries;
  if (!options.at_path.empty()) queries = std::make_unique<QueryTimesReader>(options.at_path);
  // --offline needs the whole log anyway: read it before the output is opened, so that a bad
  // row leaves an existing output file as it was.
  // Compactly: ForwardBackwardSmoother::kBytesPerSample a sample.
  ForwardBackwardSmoother smoother(params);
  if (options.offline) {
    for (ImuSample s; reader->next(s);) {
      if (smoother.size() == 0) check_mode_has_readings(options, s);
      smoother.add(s);
      if (progress && smoother.size() % kReplayProgressEvery == 0)
        progress("reading", smoother.size(), 0);
    }
  }
  std::unique_ptr<OrientationWriter> writer;
  if (!options.output_path.empty()) {
    writer =
        std::make_unique<OrientationWriter>(options.output_path, options.format, options.euler);
  }

  std::unique_ptr<TruthWriter> truth_out;
  if (scorer && !options.truth_output_path.empty()) {
    truth_out = std::make_unique<TruthWriter>(options.truth_output_path, options.format);
    scorer->truth_into(truth_out.get());
  }

  std::unique_ptr<ReplayPlot> plot;
  if (!options.svg_path.empty()) {
    plot =
        std::make_unique<ReplayPlot>(scorer ? ReplayPlot::Kind::error : ReplayPlot::Kind::attitude);
    if (scorer) scorer->plot_into(plot.get());
  }

  EstimateResampler resampler;
  double query_t = 0.0;
  bool query_pending = queries && queries->next(query_t);
  // --rate: grid time k / rate_hz, from the first multiple at or after the first estimate. Times
  // are computed from k, not summed, so the grid does not drift.
  const bool gridded = options.rate_hz > 0;
  std::int64_t grid_k = 0;
  const auto grid_time = [&](std::int64_t k) { return static_cast<double>(k) / options.rate_hz; };
  bool first = true;
  std::uint64_t consumed = 0;  // estimates
  const auto consume = [&](const Estimate& e, TrackingMode mode) {
    if (e.status & kStatusRejected) return;
    if (first) {
      report.first_t_s = e.t_s;
      report.initial_orientation = e.q;
      report.mode = mode;
      if (scorer) report.alignment = scorer->resolve_alignment(mode);
      if (plot) {
        plot->set_possible_flags(drift_flags_of(mode));
        plot->set_time_origin(e.t_s);
      }
      first = false;
      if (gridded) {
        grid_k = static_cast<std::int64_t>(std::ceil(e.t_s * options.rate_hz));
        if (grid_time(grid_k) < e.t_s) ++grid_k;  // ceil's rounding
        query_t = grid_time(grid_k);
        query_pending = true;
      }
    }
    resampler.push(e);
    if (scorer) scorer->drain(resampler);
    if (plot && !scorer) {
      constexpr double deg = 180.0 / std::numbers::pi;
      const EulerAngles<double> a = euler_angles_zyx(e.q);
      plot->add(e.t_s,
                {a.roll_rad * deg, a.pitch_rad * deg, a.yaw_rad * deg, e.bias_rad_s.x() * deg,
                 e.bias_rad_s.y() * deg, e.bias_rad_s.z() * deg},
                e.status);
    }
    ++consumed;
    if (gridded) {
      while (query_pending && query_t <= resampler.newest_t()) {
        if (report.rows_written >= kMostRowsPerSample * consumed + kRowsBeforeTheRateBound) {
          throw OptionError("rate_hz", rate_beyond_bound(options, report, e.t_s, consumed));
        }
        if (writer) writer->write(resampler.at(query_t));
        ++report.rows_written;
        query_t = grid_time(++grid_k);
      }
    } else if (queries) {
      while (query_pending && query_t <= resampler.newest_t()) {
        if (writer) writer->write(resampler.at(query_t));
        ++report.rows_written;
        query_pending = queries->next(query_t);
      }
    } else if (writer) {
      writer->write(e);
      ++report.rows_written;
    }
  };
  if (options.offline) {
    Estimate last;
    bool any = false;
    const std::uint64_t total = smoother.size();
    std::uint64_t handed_out = 0;
    if (progress) progress("smoothing", 0, total);
    smoother.run([&](const Estimate& e) {
      consume(e, smoother.mode());
      last = e;
      any = true;
      if (progress && ++handed_out % kReplayProgressEvery == 0)
        progress("smoothing", handed_out, total);
    });
    report.counters = smoother.counters();
    report.gyro_bias_rad_s = smoother.final_bias();
    report.last_t_s = any ? last.t_s : 0.0;
    if (any) report.final_orientation = last.q;
  } else {
    Tracker tracker(params);
    for (ImuSample sample; reader->next(sample);) {
      if (tracker.counters().samples == 0) check_mode_has_readings(options, sample);
      const Estimate& e = tracker.update(sample);  // resolves an automatic mode
      consume(e, tracker.mode());
      if (progress && tracker.counters().samples % kReplayProgressEvery == 0)
        progress("reading", tracker.counters().samples, 0);
    }
    report.counters = tracker.counters();
    report.gyro_bias_rad_s = tracker.gyro_bias_rad_s();
    report.last_t_s = tracker.estimate().t_s;
    report.final_orientation = tracker.estimate().q;
  }
  // Query times after the last estimate cannot be interpolated; they are still answered, so the
  // output has one row per query. (The grid of --rate ends at the last estimate.)
  while (query_pending && !gridded) {
    if (writer) writer->write(EstimateResampler::out_of_range(query_t));
    ++report.rows_written;
    query_pending = queries->next(query_t);
  }
  report.cut_last_row = reader->cut_last_row();
  report.columns_note = reader->columns_note();
  // A run that integrated nothing has no answer to write: its outputs are abandoned (what was
  // at their paths stays), and the caller says why (why_nothing_integrated).
  const bool answered = why_nothing_integrated(options, report).empty();
  if (writer && answered) writer->close();
  if (truth_out && answered) truth_out->close();

  if (scorer) report.score = scorer->take();
  if (plot && answered)
    write_file_replacing(options.svg_path, plot->svg(plot_title(options, report)));
  return report;
}

std::string why_nothing_integrated(const ReplayOptions& options, const ReplayReport& report) {
  const TrackerCounters& c = report.counters;
  if (c.integrated > 0) return {};
  if (c.samples == 0) {
    return options.protocol.empty() ? "the log has no sample rows"
                                    : "no " + options.protocol + " frame was decoded from it";
  }
  const std::uint64_t refused = c.rejected_non_finite + c.rejected_implausible;
  if (refused >= c.samples) {
    return "every sample was refused (" + std::to_string(c.rejected_non_finite) + " non-finite, " +
           std::to_string(c.rejected_implausible) +
           " beyond any IMU's range): are the units those of the columns?";
  }
  if (c.samples - refused == 1) return "it has one usable sample: integrating needs two";
  if (c.gaps > 0) {
    return "every interval between samples was a gap longer than --max-gap (" +
           format_shortest(options.tracker.max_gap_s) + " s): is the time column in seconds?";
  }
  return "no interval between its samples could be integrated";
}

}  // namespace imutrack
