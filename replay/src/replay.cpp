#include "imutrack/replay/replay.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <numbers>
#include <optional>

#include "imutrack/bags/log_samples.hpp"
#include "imutrack/bags/message_truth_source.hpp"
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
#include "imutrack/logs/retimed_sample_source.hpp"
#include "imutrack/logs/sample_log_reader.hpp"
#include "imutrack/logs/truth_log_reader.hpp"
#include "imutrack/logs/truth_writer.hpp"
#include "imutrack/replay/prefetching_sample_source.hpp"
#include "imutrack/replay/replay_plot.hpp"
#include "imutrack/replay/temporary_file_spool.hpp"
#include "imutrack/replay/usable_cpus.hpp"
#include "imutrack/tracker/estimate_resampler.hpp"
#include "imutrack/tracker/euler_angles.hpp"
#include "imutrack/tracker/forward_backward_smoother.hpp"
#include "replay_outputs.hpp"
#include "truth_scorer.hpp"
#include "write_behind_outputs.hpp"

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

// The truth to score against: the truth log, or the log's own IMU messages.
std::unique_ptr<TruthSource> open_truth(const ReplayOptions& options) {
  if (options.truth_from_message) {
    return std::make_unique<bags::MessageTruthSource>(options.log_path, options.topics);
  }
  return std::make_unique<TruthLogReader>(options.truth_path);
}

Eigen::Quaterniond first_valid_truth(const ReplayOptions& options) {
  const auto truth = open_truth(options);
  TruthSample row;
  while (truth->next(row)) {
    if (row.valid) return row.q;
  }
  if (options.truth_from_message) {
    throw IoError::in_file(options.log_path, "no IMU message with an orientation to start from");
  }
  throw IoError::in_file(options.truth_path,
                         "no valid (non-nan) row in the truth log to start from");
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

}  // namespace

namespace {

// A sample log, re-timed as options.time_base says (a fit needs its repeated times too).
std::unique_ptr<SampleSource> open_sample_log(const ReplayOptions& options) {
  ColumnLayout columns;
  if (!options.columns.empty()) {
    try {
      columns = parse_column_layout(options.columns);
    } catch (const std::invalid_argument& e) {
      throw OptionError("columns", e.what());
    }
  }
  const auto order = options.time_base == TimeBase::as_given
                         ? TimeColumnOrder::Rule::strictly_increasing
                         : TimeColumnOrder::Rule::non_decreasing;
  std::unique_ptr<SampleSource> log = bags::open_log_samples(
      options.log_path, {options.columns.empty() ? nullptr : &columns, order, options.topics});
  // Pipelined, the reader's thread reads and parses; the re-timing runs on the tracker's, which
  // has time to spare (reading and parsing is the longest stage).
  if (options.pipelined) log = std::make_unique<PrefetchingSampleSource>(std::move(log));
  if (options.time_base == TimeBase::as_given) return log;
  return std::make_unique<RetimedSampleSource>(std::move(log), options.time_base);
}

}  // namespace

std::unique_ptr<SampleSource> open_samples(const ReplayOptions& options) {
  if (options.protocol.empty()) return open_sample_log(options);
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

namespace {

// The tracker's parameters for this replay: the options', with a bias from --bias-window and an
// initial orientation from the truth when asked for (what they found goes into the report).
TrackerParams tracker_params_for(const ReplayOptions& options, ReplayReport& report) {
  TrackerParams params = options.tracker;
  if (options.bias_window) {
    const RestBiasAccumulator rest = mean_gyro_over_window(options, *options.bias_window);
    params.gyro_bias_rad_s = rest.mean_rad_s();
    report.bias_window_samples = rest.count();
    report.bias_window_stddev_rad_s = rest.stddev_rad_s();
  }
  if (options.init_from_truth) params.initial_orientation = first_valid_truth(options);
  return params;
}

// --offline: the whole log into the smoother, before any output is opened (so that a bad row
// leaves an existing output file as it was). It spools the log to a temporary file.
void read_whole_log(const ReplayOptions& options, SampleSource& reader,
                    ForwardBackwardSmoother& smoother, const ReplayProgress& progress) {
  for (ImuSample s; reader.next(s);) {
    if (smoother.size() == 0) check_mode_has_readings(options, s);
    smoother.add(s);
    if (progress && smoother.size() % kReplayProgressEvery == 0)
      progress("reading", smoother.size(), 0);
  }
}

// The log read again beside the smoother's estimates, which carry no readings: the sample of
// each estimate's time, for an output that records the readings (--offline --format mcap).
class ReadingsAgain {
 public:
  explicit ReadingsAgain(std::unique_ptr<SampleSource> source) : source_(std::move(source)) {
    has_ = source_ && source_->next(sample_);
  }
  /// The next sample at t_s, or null (the estimates come in time order, one per sample; two
  /// samples of one time are handed out in turn).
  const ImuSample* at(double t_s) {
    if (handed_out_) has_ = source_->next(sample_);
    handed_out_ = false;
    while (has_ && sample_.t_s < t_s) has_ = source_->next(sample_);
    if (!has_ || sample_.t_s != t_s) return nullptr;
    handed_out_ = true;
    return &sample_;
  }

 private:
  std::unique_ptr<SampleSource> source_;
  ImuSample sample_;
  bool has_ = false, handed_out_ = false;
};

// The smoother's estimates into the outputs, and what it ended with into the report.
void smooth_into(ForwardBackwardSmoother& smoother, WriteBehindOutputs& outputs,
                 ReadingsAgain& readings, ReplayReport& report, const ReplayProgress& progress,
                 const std::function<void(const Estimate&)>& on_estimate) {
  Estimate last;
  bool any = false;
  const std::uint64_t total = smoother.size();
  std::uint64_t handed_out = 0;
  if (progress) progress("smoothing", 0, total);
  smoother.run([&](const Estimate& e) {
    if (on_estimate) on_estimate(e);
    outputs.consume(e, smoother.mode(), readings.at(e.t_s));
    last = e;
    any = true;
    if (progress && ++handed_out % kReplayProgressEvery == 0)
      progress("smoothing", handed_out, total);
  });
  report.counters = smoother.counters();
  report.gyro_bias_rad_s = smoother.final_bias();
  report.last_t_s = any ? last.t_s : 0.0;
  if (any) report.final_orientation = last.q;
}

// The live tracker over the log, sample by sample, into the outputs.
void track_into(const ReplayOptions& options, const TrackerParams& params, SampleSource& reader,
                WriteBehindOutputs& outputs, bool with_readings, ReplayReport& report,
                const ReplayProgress& progress) {
  Tracker tracker(params);
  for (ImuSample sample; reader.next(sample);) {
    if (tracker.counters().samples == 0) check_mode_has_readings(options, sample);
    const Estimate& e = tracker.update(sample);  // resolves an automatic mode
    if (options.on_estimate) options.on_estimate(e);
    outputs.consume(e, tracker.mode(), with_readings ? &sample : nullptr);
    if (progress && tracker.counters().samples % kReplayProgressEvery == 0)
      progress("reading", tracker.counters().samples, 0);
  }
  report.counters = tracker.counters();
  report.gyro_bias_rad_s = tracker.gyro_bias_rad_s();
  report.last_t_s = tracker.estimate().t_s;
  report.final_orientation = tracker.estimate().q;
}

}  // namespace

// The stages: check, read (inputs first, so that a missing or malformed input never truncates an
// existing output file), track or smooth, score and write.
ReplayReport run_replay(const ReplayOptions& asked, const ReplayProgress& progress) {
  validate(asked);
  // On one CPU the stages' threads would only take turns (8% slower, measured on 2 M rows).
  ReplayOptions pipelined_where_it_helps = asked;
  pipelined_where_it_helps.pipelined = asked.pipelined && usable_cpus() > 1;
  const ReplayOptions& options = pipelined_where_it_helps;
  ReplayReport report;
  const TrackerParams params = tracker_params_for(options, report);
  std::unique_ptr<SampleSource> reader = open_samples(options);
  if (options.pipelined && !options.protocol.empty()) {  // a log's is read ahead already
    reader = std::make_unique<PrefetchingSampleSource>(std::move(reader));
  }
  report.utc_start_ns = reader->utc_start_ns();
  std::unique_ptr<TruthScorer> scorer;
  if (!options.truth_path.empty() || options.truth_from_message) {
    scorer = std::make_unique<TruthScorer>(open_truth(options), options.segments_path,
                                           options.alignment);
  }
  std::unique_ptr<QueryTimesReader> queries;
  if (!options.at_path.empty()) queries = std::make_unique<QueryTimesReader>(options.at_path);
  std::optional<ForwardBackwardSmoother> smoother;
  if (options.offline) {
    smoother.emplace(params,
                     std::make_unique<TemporaryFileSpool>(TemporaryFileSpool::default_folder()));
    read_whole_log(options, *reader, *smoother, progress);
  }

  ReplayOutputs outputs(options, report, std::move(scorer), std::move(queries));
  {
    WriteBehindOutputs writing(outputs, options.pipelined);
    if (smoother) {
      ReadingsAgain readings(outputs.wants_readings() ? open_samples(options) : nullptr);
      smooth_into(*smoother, writing, readings, report, progress, options.on_estimate);
    } else {
      track_into(options, params, *reader, writing, outputs.wants_readings(), report, progress);
    }
    writing.finish();
  }
  report.cut_last_row = reader->cut_last_row();
  report.columns_note = reader->columns_note();
  report.time_note = reader->time_note();
  outputs.finish();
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
