// Reads a sample log: "# key: value" metadata, then the header
//   t_s,gx,gy,gz[,ax,ay,az][,mx,my,mz]
// (any order; further columns are ignored), one row per sample: time in seconds, gyro in rad/s,
// accel in m/s², mag in µT. Plain or .gz. Time must be finite and strictly increasing: a log that
// goes back in time is malformed, and the error names the line.
//
// A CSV in another program's layout is read too:
// - with a ColumnLayout (`--columns t:ms,gx:dps,...`, logs/column_layout.hpp): the file's columns
//   in order, converted to SI, whatever the header names them;
// - without one, when the header lacks t_s,gx,gy,gz: by its names as people spell them
//   (timestamp_ms, gyro_x_dps, AccX(g), ...), recognised by recognise_column_names();
//   columns_note() then says how each column was read, for the user to see.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "imutrack/logs/column_layout.hpp"
#include "imutrack/logs/csv_table_reader.hpp"
#include "imutrack/logs/sample_source.hpp"
#include "imutrack/tracker/imu_sample.hpp"

namespace imutrack {

class SampleLogReader final : public SampleSource {
 public:
  static constexpr const char* kExpected =
      "a sample log with columns t_s,gx,gy,gz[,ax,ay,az][,mx,my,mz] (or --columns naming the "
      "file's own, e.g. t:ms,gx:dps,gy:dps,gz:dps)";

  /// Opens path and reads its header. With columns, the file's columns are read by it; without,
  /// by name. Throws IoError naming the file and line, and what was expected.
  /// time_order: non_decreasing lets repeated times through, for a source that re-times them
  /// (RetimedSampleSource).
  explicit SampleLogReader(
      std::string path, const ColumnLayout* columns = nullptr,
      TimeColumnOrder::Rule time_order = TimeColumnOrder::Rule::strictly_increasing);

  /// The next sample; false at the end. Throws IoError naming file, line and column.
  bool next(ImuSample& sample) override;
  std::string cut_last_row() const override { return table_.cut_last_row(); }

  bool has_accel() const { return accel_[0] != kAbsent; }
  bool has_mag() const { return mag_[0] != kAbsent; }
  const CsvTableReader& table() const { return table_; }
  /// How the columns were read when not by their standard names ("t=timestamp_ms [ms], ...");
  /// empty otherwise.
  std::string columns_note() const override { return columns_note_; }
  /// The magnetometer's unit: "uT", or as the log's `# mag_unit:` or the layout says.
  const std::string& mag_unit() const { return mag_unit_; }
  /// The log's `# start:` metadata (ISO 8601 UTC, as recordings write it), when it has one.
  std::optional<std::int64_t> utc_start_ns() const override { return utc_start_ns_; }
  const std::string& path() const { return table_.path(); }
  std::size_t line_number() const { return table_.line_number(); }

 private:
  static constexpr std::size_t kAbsent = static_cast<std::size_t>(-1);
  std::array<std::size_t, 3> optional_triplet(const char* x, const char* y, const char* z) const;
  void use_layout(const ColumnLayout& layout);

  CsvTableReader table_;
  std::size_t t_ = kAbsent;
  std::array<std::size_t, 3> gyro_{kAbsent, kAbsent, kAbsent};
  std::array<std::size_t, 3> accel_{kAbsent, kAbsent, kAbsent};
  std::array<std::size_t, 3> mag_{kAbsent, kAbsent, kAbsent};
  // Factors to SI, per column read (1 for the standard names).
  double t_to_s_ = 1.0;
  std::array<double, 3> gyro_to_si_{1.0, 1.0, 1.0};
  std::array<double, 3> accel_to_si_{1.0, 1.0, 1.0};
  std::array<double, 3> mag_to_si_{1.0, 1.0, 1.0};
  std::string columns_note_;
  std::string mag_unit_ = "uT";
  std::optional<std::int64_t> utc_start_ns_;
  std::vector<double> row_;
  TimeColumnOrder time_order_;
};

/// Every sample of a log, for the commands that need the whole of it (calibration, emulation).
/// Throws IoError as SampleLogReader does. With cut_row, receives cut_last_row()'s diagnostic.
std::vector<ImuSample> read_sample_log(const std::string& path, std::string* cut_row = nullptr);

/// A whole log and what its reader said about it.
struct SampleLog {
  std::vector<ImuSample> samples;
  std::string cut_last_row;  ///< see SampleSource::cut_last_row()
  std::string columns_note;  ///< see SampleLogReader::columns_note()
  bool has_accel = false, has_mag = false;
};
/// Every sample of a log read with columns (or by name without), as SampleLogReader does.
SampleLog load_sample_log(const std::string& path, const ColumnLayout* columns);

}  // namespace imutrack
