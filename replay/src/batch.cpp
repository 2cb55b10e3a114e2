#include "imutrack/replay/batch.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include "imutrack/logs/io_error.hpp"
#include "imutrack/logs/option_error.hpp"

namespace imutrack {

namespace {

namespace fs = std::filesystem;

// NAME for NAME.csv, NAME.csv.gz, NAME.bag or NAME.mcap; empty for any other file name.
std::string log_name(const std::string& file_name) {
  for (const std::string suffix : {".csv.gz", ".csv", ".bag", ".mcap"}) {
    if (file_name.size() > suffix.size() && file_name.ends_with(suffix)) {
      return file_name.substr(0, file_name.size() - suffix.size());
    }
  }
  return {};
}

bool is_companion(const std::string& name) {
  return name.ends_with("_truth") || name.ends_with("_movement_segments");
}

// The entry for the log at path, if NAME_truth.csv[.gz] is beside it, or (truth_from_message) if
// it is a bag or MCAP file, scored against its own messages.
bool entry_for(const fs::path& path, BatchEntry& entry, bool truth_from_message) {
  const std::string name = log_name(path.filename().string());
  if (name.empty() || is_companion(name)) return false;
  const fs::path dir = path.parent_path();
  // A bag or MCAP file keeps its extension in the table: NAME.bag and NAME.mcap may lie side
  // by side.
  const std::string extension = path.extension().string();
  const bool topics = extension == ".bag" || extension == ".mcap";
  const std::string shown_name = topics ? name + extension : name;
  if (truth_from_message && topics) {
    entry = {shown_name, path.string(), "", ""};
    return true;
  }
  for (const char* ext : {".csv.gz", ".csv"}) {
    const fs::path truth = dir / (name + "_truth" + ext);
    if (fs::is_regular_file(truth)) {
      entry.name = shown_name;
      entry.log_path = path.string();
      entry.truth_path = truth.string();
      const fs::path segments = dir / (name + "_movement_segments.csv");
      entry.segments_path = fs::is_regular_file(segments) ? segments.string() : "";
      return true;
    }
  }
  return false;
}

struct Row {
  std::string name, mode, error;
  std::uint64_t samples = 0, scored = 0;
  double total = NAN, heading = NAN, inclination = NAN;
  double at_rest = NAN, accel_rejected = NAN, mag_rejected = NAN;
  /// The two closing rows: the mean of the scored logs' figures (no counts), and the total of
  /// their samples and scored rows (no figures).
  enum class Summary { none, mean, total } summary = Summary::none;
};

double percent(std::uint64_t part, std::uint64_t whole) {
  return whole ? 100.0 * static_cast<double>(part) / static_cast<double>(whole) : NAN;
}

// The per-log rows, then the mean over the logs that were scored, then their totals.
std::vector<Row> table_rows(const std::vector<BatchLogFigures>& logs) {
  std::vector<Row> rows;
  Row mean;  // sums first, then means
  mean.name = "mean";
  mean.summary = Row::Summary::mean;
  mean.total = mean.heading = mean.inclination = 0.0;
  mean.at_rest = mean.accel_rejected = mean.mag_rejected = 0.0;
  int scored_logs = 0, flagged_logs = 0;
  for (const BatchLogFigures& f : logs) {
    Row row;
    row.name = f.name;
    row.error = f.error;
    if (f.error.empty()) {
      row.samples = f.samples;
      row.mode = tracking_mode_name(f.mode);
      if (f.scored_rows > 0) {
        row.scored = f.scored_rows;
        row.total = f.total_deg;
        row.heading = f.heading_deg;
        row.inclination = f.inclination_deg;
        mean.samples += row.samples;
        mean.scored += row.scored;
        mean.total += row.total;
        mean.heading += row.heading;
        mean.inclination += row.inclination;
        ++scored_logs;
        if (f.mode != TrackingMode::gyro) {
          row.at_rest = percent(f.at_rest_rows, row.scored);
          row.accel_rejected = percent(f.accel_rejected_rows, row.scored);
          row.mag_rejected =
              f.mode == TrackingMode::nine_d ? percent(f.mag_rejected_rows, row.scored) : NAN;
          mean.at_rest += row.at_rest;
          mean.accel_rejected += row.accel_rejected;
          mean.mag_rejected += std::isnan(row.mag_rejected) ? 0.0 : row.mag_rejected;
          ++flagged_logs;
        }
      }
    }
    rows.push_back(row);
  }
  const auto average = [](double sum, int n) { return n ? sum / n : NAN; };
  mean.total = average(mean.total, scored_logs);
  mean.heading = average(mean.heading, scored_logs);
  mean.inclination = average(mean.inclination, scored_logs);
  mean.at_rest = average(mean.at_rest, flagged_logs);
  mean.accel_rejected = average(mean.accel_rejected, flagged_logs);
  const bool any_nine_d = std::any_of(rows.begin(), rows.end(),
                                      [](const Row& r) { return !std::isnan(r.mag_rejected); });
  mean.mag_rejected = any_nine_d ? average(mean.mag_rejected, flagged_logs) : NAN;
  Row total;
  total.name = "total";
  total.summary = Row::Summary::total;
  total.samples = mean.samples;
  total.scored = mean.scored;
  rows.push_back(mean);
  rows.push_back(total);
  return rows;
}

// A count, or empty in the mean row.
std::string count_of(const Row& r, std::uint64_t n) {
  return r.summary == Row::Summary::mean ? "" : std::to_string(n);
}

// "%.<decimals>f", or empty for NaN (not scored, or not this mode's flag).
std::string fixed(double v, int decimals) {
  if (std::isnan(v)) return {};
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, v);
  return text;
}

}  // namespace

std::vector<BatchEntry> find_batch_entries(const std::vector<std::string>& paths,
                                           bool truth_from_message) {
  std::vector<BatchEntry> entries;
  for (const std::string& p : paths) {
    std::error_code ec;
    const fs::file_status status = fs::status(p, ec);
    if (fs::is_directory(status)) {
      for (const fs::directory_entry& f : fs::directory_iterator(p)) {
        BatchEntry e;
        if (f.is_regular_file() && entry_for(f.path(), e, truth_from_message)) {
          entries.push_back(e);
        }
      }
    } else if (fs::is_regular_file(status)) {
      BatchEntry e;
      if (!entry_for(p, e, truth_from_message)) {
        throw IoError::in_file(p, "no NAME_truth.csv[.gz] beside this log to score it against");
      }
      entries.push_back(e);
    } else {
      throw IoError::in_file(p, "no such file or folder");
    }
  }
  if (entries.empty()) {
    throw OptionError("paths",
                      "no sample log with its truth (NAME.csv[.gz] and NAME_truth.csv[.gz]) found");
  }
  std::sort(entries.begin(), entries.end(), [](const BatchEntry& a, const BatchEntry& b) {
    return a.name != b.name ? a.name < b.name : a.log_path < b.log_path;
  });
  return entries;
}

std::vector<BatchResult> run_batch(const std::vector<BatchEntry>& entries,
                                   const ReplayOptions& options, unsigned jobs,
                                   const std::function<void(std::size_t done)>& on_done) {
  if (!options.output_path.empty() || !options.at_path.empty()) {
    throw OptionError(options.output_path.empty() ? "at_path" : "output_path",
                      "a batch writes a table, not orientation outputs");
  }
  std::vector<BatchResult> results(entries.size());
  std::atomic<std::size_t> next{0}, done{0};
  const auto work = [&] {
    for (std::size_t i; (i = next.fetch_add(1)) < entries.size();) {
      BatchResult& r = results[i];
      r.entry = entries[i];
      ReplayOptions o = options;
      o.log_path = r.entry.log_path;
      o.truth_path = r.entry.truth_path;
      o.truth_from_message = options.truth_from_message && o.truth_path.empty();
      o.segments_path = r.entry.segments_path;
      o.pipelined = false;  // the batch's threads are the parallelism
      try {
        r.report = run_replay(o);
        if (const std::string why = why_nothing_integrated(o, r.report); !why.empty()) {
          r.error = o.log_path + ": nothing integrated: " + why;
        }
      } catch (const std::exception& e) {
        r.error = e.what();
      }
      const std::size_t finished = ++done;
      if (on_done) on_done(finished);
    }
  };
  const unsigned threads =
      static_cast<unsigned>(std::min<std::size_t>(std::max(1u, jobs), entries.size()));
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  return results;
}

BatchLogFigures figures_of(const BatchResult& result) {
  BatchLogFigures f;
  f.name = result.entry.name;
  f.error = result.error;
  if (!f.error.empty()) return f;
  const ReplayReport& r = result.report;
  f.samples = r.counters.samples;
  f.mode = r.mode;
  if (r.score && r.score->rms.count() > 0) {
    const ReplayScore& s = *r.score;
    f.scored_rows = s.rms.count();
    f.total_deg = s.rms.total_deg();
    f.heading_deg = s.rms.heading_deg();
    f.inclination_deg = s.rms.inclination_deg();
    f.at_rest_rows = s.at_rest_rows;
    f.accel_rejected_rows = s.accel_rejected_rows;
    f.mag_rejected_rows = s.mag_rejected_rows;
  }
  return f;
}

namespace {

std::vector<BatchLogFigures> figures_of(const std::vector<BatchResult>& results) {
  std::vector<BatchLogFigures> logs;
  for (const BatchResult& r : results) logs.push_back(figures_of(r));
  return logs;
}

}  // namespace

std::string batch_table_csv(const std::vector<BatchResult>& results) {
  return batch_table_csv(figures_of(results));
}

std::string batch_table_markdown(const std::vector<BatchResult>& results) {
  return batch_table_markdown(figures_of(results));
}

std::string batch_table_csv(const std::vector<BatchLogFigures>& logs) {
  std::string out =
      "name,samples,mode,rows_scored,total_deg,heading_deg,inclination_deg,at_rest_pct,"
      "accel_rejected_pct,mag_rejected_pct,error\n";
  for (const Row& r : table_rows(logs)) {
    std::string error = r.error;
    std::replace(error.begin(), error.end(), ',', ';');  // one field, whatever it says
    out += r.name + "," + count_of(r, r.samples) + "," + r.mode + "," + count_of(r, r.scored) +
           "," + fixed(r.total, 3) + "," + fixed(r.heading, 3) + "," + fixed(r.inclination, 3) +
           "," + fixed(r.at_rest, 1) + "," + fixed(r.accel_rejected, 1) + "," +
           fixed(r.mag_rejected, 1) + "," + error + "\n";
  }
  return out;
}

std::string batch_table_markdown(const std::vector<BatchLogFigures>& logs) {
  std::string out =
      "| log | mode | rows scored | total ° | heading ° | inclination ° | at rest % | accel "
      "rejected % | mag rejected % |\n|---|---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const Row& r : table_rows(logs)) {
    if (!r.error.empty()) {
      out += "| " + r.name + " | error: " + r.error + " |||||||\n";
      continue;
    }
    const std::string name = r.summary == Row::Summary::none ? r.name : "**" + r.name + "**";
    out += "| " + name + " | " + r.mode + " | " + count_of(r, r.scored) + " | " +
           fixed(r.total, 3) + " | " + fixed(r.heading, 3) + " | " + fixed(r.inclination, 3) +
           " | " + fixed(r.at_rest, 1) + " | " + fixed(r.accel_rejected, 1) + " | " +
           fixed(r.mag_rejected, 1) + " |\n";
  }
  return out;
}

}  // namespace imutrack
