// `imutrack replay --batch DIR|LOG...`: every log of a dataset with truth beside it, replayed with
// the same options on -j threads, scored into one table (replay/batch.hpp).
#pragma once

#include <string>
#include <vector>

#include "imutrack/replay/replay.hpp"

namespace imutrack {

struct BatchArguments {
  std::vector<std::string> paths;  ///< folders, or logs with NAME_truth.csv[.gz] beside them
  unsigned jobs = 0;               ///< 0: one per core
  std::string table;               ///< write the table as CSV here ("-": stdout); empty: none
};

/// Runs the batch with the options a single replay would take (log, truth and segments are set
/// per log). Prints the Markdown table (to stderr when the CSV goes to stdout); exit 1 when a log
/// failed, after the others were replayed and the table written.
int run_batch_command(const ReplayOptions& options, const BatchArguments& batch);

}  // namespace imutrack
