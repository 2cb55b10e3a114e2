// The scoring stage of a replay: estimates against a truth log read alongside them, each truth row
// compared with the estimate resampled at its time (BROAD's method), inside the movement segments
// when there are.
#pragma once

#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "imutrack/logs/movement_segments.hpp"
#include "imutrack/logs/truth_log_reader.hpp"
#include "imutrack/logs/truth_writer.hpp"
#include "imutrack/replay/replay.hpp"
#include "imutrack/replay/replay_plot.hpp"
#include "imutrack/tracker/estimate_resampler.hpp"

namespace imutrack {

class TruthScorer {
 public:
  TruthScorer(std::unique_ptr<TruthSource> truth, const std::string& segments_path,
              ScoreAlignment alignment)
      : truth_(std::move(truth)), alignment_(alignment) {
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
    pending_ = truth_->next(row_);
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

  std::unique_ptr<TruthSource> truth_;
  std::vector<TimeSegment> segments_;
  ScoreAlignment alignment_;
  TruthSample row_;
  bool pending_ = false;
  ReplayScore score_;
  ReplayPlot* plot_ = nullptr;
  TruthWriter* truth_out_ = nullptr;
};

}  // namespace imutrack
