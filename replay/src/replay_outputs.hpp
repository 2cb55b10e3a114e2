// The writing stage of a replay: where its estimates go, in order. Each one is resampled, scored
// (truth_scorer.hpp), drawn, and written: at every sample, at the query times of --at, or on the
// grid of --rate. finish() completes the outputs, or abandons them when nothing was integrated.
#pragma once

#include <cstdint>
#include <memory>

#include "imutrack/bags/mcap_estimate_writer.hpp"
#include "imutrack/logs/orientation_writer.hpp"
#include "imutrack/logs/query_times_reader.hpp"
#include "imutrack/logs/truth_writer.hpp"
#include "imutrack/replay/replay.hpp"
#include "imutrack/replay/replay_plot.hpp"
#include "imutrack/tracker/estimate_resampler.hpp"
#include "truth_scorer.hpp"

namespace imutrack {

class ReplayOutputs {
 public:
  /// Opens the outputs the options name (after the inputs are open: a bad input never truncates
  /// an output). scorer and queries may be null.
  ReplayOutputs(const ReplayOptions& options, ReplayReport& report,
                std::unique_ptr<TruthScorer> scorer, std::unique_ptr<QueryTimesReader> queries);

  /// One estimate, in time order; a refused sample's is skipped. Throws OptionError (rate_hz)
  /// when the --rate grid outgrows the log.
  /// reading, when given (wants_readings()), is the sample e is of: written before it.
  void consume(const Estimate& e, TrackingMode mode, const ImuSample* reading = nullptr);
  /// Whether an output records the input readings too (--format mcap; --offline too, unless the
  /// log is standard input, which cannot be read again): consume()'s caller then hands them over.
  bool wants_readings() const { return mcap_ != nullptr && readings_can_be_read(options_); }
  static bool readings_can_be_read(const ReplayOptions& options) {
    return !options.offline || options.log_path != "-";
  }

  /// After the last estimate: query times past it are answered out of range, the outputs are
  /// completed (or abandoned when nothing was integrated), and the score goes into the report.
  void finish();

 private:
  void start(const Estimate& e, TrackingMode mode);
  void plot_attitude(const Estimate& e);
  void write_rows(const Estimate& e);
  /// Grid time k / rate_hz: computed from k, not summed, so the grid does not drift.
  double grid_time(std::int64_t k) const { return static_cast<double>(k) / options_.rate_hz; }

  const ReplayOptions& options_;
  ReplayReport& report_;
  std::unique_ptr<TruthScorer> scorer_;
  std::unique_ptr<QueryTimesReader> queries_;
  /// The orientation output: writer_ for the line formats, mcap_ for mcap.
  void write_estimate(const Estimate& e);
  std::unique_ptr<OrientationWriter> writer_;
  std::unique_ptr<bags::McapEstimateWriter> mcap_;
  std::unique_ptr<TruthWriter> truth_out_;
  std::unique_ptr<ReplayPlot> plot_;
  EstimateResampler resampler_;
  double query_t_ = 0.0;
  bool query_pending_ = false;
  const bool gridded_;  ///< --rate
  std::int64_t grid_k_ = 0;
  bool first_ = true;
  std::uint64_t consumed_ = 0;  ///< estimates
};

}  // namespace imutrack
