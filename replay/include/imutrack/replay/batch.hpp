// `imutrack replay --batch`: a whole dataset in one command. Every log that has ground truth
// beside it is replayed with the same options, on several threads, and the scores come back as
// one table: per log, then their mean.
//
// A dataset is folders of NAME.csv[.gz] sample logs, each with NAME_truth.csv[.gz] beside it and,
// when there is one, NAME_movement_segments.csv (BROAD's layout). A log without truth is not part
// of it: there is nothing to score.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "imutrack/replay/replay.hpp"

namespace imutrack {

struct BatchEntry {
  std::string name;           ///< NAME: the log's file name without .csv[.gz] (NAME.bag, NAME.mcap)
  std::string log_path;       ///< NAME.csv, NAME.csv.gz, NAME.bag or NAME.mcap
  std::string truth_path;     ///< NAME_truth.csv[.gz]; empty: scored against its own messages
  std::string segments_path;  ///< NAME_movement_segments.csv, or empty
};

/// The logs of a dataset, sorted by name: each path is a folder (its NAME.csv[.gz], NAME.bag and
/// NAME.mcap that have truth beside them) or a log (which must have truth beside it). With
/// truth_from_message, every bag and MCAP file is a log scored against its own IMU messages
/// (ReplayOptions::truth_from_message) unless it has a truth log beside it. Throws IoError for a
/// path that does not exist, a log without truth, or when no log with truth is found at all.
std::vector<BatchEntry> find_batch_entries(const std::vector<std::string>& paths,
                                           bool truth_from_message = false);

struct BatchResult {
  BatchEntry entry;
  ReplayReport report;  ///< when error is empty
  std::string error;    ///< the one-line error that stopped this log's replay, if any
};

/// Replays every entry with options (its log, truth and segments set per entry; options'
/// output_path and at_path must be empty) on `jobs` threads (at least 1). The results are in the
/// entries' order and do not depend on jobs: each replay is the single replay of that log.
/// on_done, if set, is called from the worker threads as each log is done, with the number done
/// so far.
std::vector<BatchResult> run_batch(const std::vector<BatchEntry>& entries,
                                   const ReplayOptions& options, unsigned jobs,
                                   const std::function<void(std::size_t done)>& on_done = {});

/// What the table says of one log: its error, or its samples, mode and scores. A replay run
/// anywhere (another process, another machine: Python's imutrack.batch) fills it as well as
/// run_batch's, and makes the same table.
struct BatchLogFigures {
  std::string name;
  std::string error;  ///< the one-line error that stopped its replay, if any
  std::uint64_t samples = 0;
  TrackingMode mode = TrackingMode::gyro;
  std::uint64_t scored_rows = 0;                               ///< 0: not scored
  double total_deg = 0, heading_deg = 0, inclination_deg = 0;  ///< RMS over the scored rows
  /// Of the scored rows, how many had each of the drift correction's flags.
  std::uint64_t at_rest_rows = 0, accel_rejected_rows = 0, mag_rejected_rows = 0;
};

BatchLogFigures figures_of(const BatchResult& result);

/// The table as CSV: name,samples,mode,rows_scored,total_deg,heading_deg,inclination_deg,
/// at_rest_pct,accel_rejected_pct,mag_rejected_pct,error, one row per log, then "mean" (the mean
/// of the scored logs' figures) and "total" (their samples and scored rows). Angles with 3
/// decimals, as a single replay prints them.
std::string batch_table_csv(const std::vector<BatchLogFigures>& logs);
std::string batch_table_csv(const std::vector<BatchResult>& results);

/// The same table in Markdown, for the terminal.
std::string batch_table_markdown(const std::vector<BatchLogFigures>& logs);
std::string batch_table_markdown(const std::vector<BatchResult>& results);

}  // namespace imutrack
