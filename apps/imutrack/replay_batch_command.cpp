#include "replay_batch_command.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "cli_values.hpp"
#include "imutrack/logs/option_error.hpp"
#include "imutrack/logs/output_file.hpp"
#include "imutrack/logs/output_paths.hpp"
#include "imutrack/replay/batch.hpp"
#include "imutrack/replay/usable_cpus.hpp"
#include "terminal_progress.hpp"

namespace imutrack {

using cli::TerminalProgress;

int run_batch_command(const ReplayOptions& options, const BatchArguments& batch) {
  if (!options.output_path.empty() || !options.at_path.empty() || !options.truth_path.empty() ||
      !options.segments_path.empty() || !options.protocol.empty()) {
    throw cli::UsageError(
        "--batch: each log's truth and segments are found beside it, and the output is the "
        "table: no -o, --at, --truth, --segments or --protocol (use --table FILE)");
  }
  std::vector<BatchEntry> entries;
  try {
    entries = find_batch_entries(batch.paths, options.truth_from_message);
  } catch (const OptionError& e) {
    throw cli::UsageError(e.spelled([](std::string_view) { return std::string("--batch"); }));
  }
  if (!batch.table.empty() && batch.table != "-") {
    for (const BatchEntry& e : entries) {
      refuse_output_over_input("--table", batch.table, {e.log_path, e.truth_path});
    }
  }
  const unsigned jobs = batch.jobs ? batch.jobs : usable_cpus();
  const auto start = std::chrono::steady_clock::now();
  std::vector<BatchResult> results;
  {
    TerminalProgress progress("replaying logs:", entries.size());
    results = run_batch(entries, options, jobs, [&](std::size_t done) { progress.update(done); });
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::FILE* terminal = batch.table == "-" ? stderr : stdout;
  std::fprintf(terminal, "%s", batch_table_markdown(results).c_str());
  const unsigned threads = std::min<unsigned>(jobs, static_cast<unsigned>(results.size()));
  std::fprintf(terminal, "%zu logs on %u thread%s in %.2f s\n", results.size(), threads,
               threads == 1 ? "" : "s", wall_s);
  if (batch.table == "-") {
    std::fputs(batch_table_csv(results).c_str(), stdout);
  } else if (!batch.table.empty()) {
    write_file_replacing(batch.table, batch_table_csv(results));
  }
  int failed = 0;
  for (const BatchResult& r : results) {
    if (!r.error.empty()) {
      std::fprintf(stderr, "imutrack replay: %s\n", r.error.c_str());
      ++failed;
    }
  }
  return failed ? 1 : 0;
}

}  // namespace imutrack
