// Reads a sample log: "# key: value" metadata, then the header
//   t_s,gx,gy,gz[,ax,ay,az][,mx,my,mz]
// (any order; further columns are ignored), one row per sample: time in seconds, gyro in rad/s,
// accel in m/s², mag in µT. Plain or .gz. Time must be finite and strictly increasing: a log that
// goes back in time is malformed, and the error names the line.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "imutrack/logs/csv_table_reader.hpp"
#include "imutrack/logs/sample_source.hpp"
#include "imutrack/tracker/imu_sample.hpp"

namespace imutrack {

class SampleLogReader final : public SampleSource {
 public:
  static constexpr const char* kExpected =
      "a sample log with columns t_s,gx,gy,gz[,ax,ay,az][,mx,my,mz]";

  explicit SampleLogReader(std::string path);

  /// The next sample; false at the end. Throws IoError naming file, line and column.
  bool next(ImuSample& sample) override;
  std::string cut_last_row() const override { return table_.cut_last_row(); }

  bool has_accel() const { return accel_[0] != kAbsent; }
  bool has_mag() const { return mag_[0] != kAbsent; }
  const CsvTableReader& table() const { return table_; }
  const std::string& path() const { return table_.path(); }
  std::size_t line_number() const { return table_.line_number(); }

 private:
  static constexpr std::size_t kAbsent = static_cast<std::size_t>(-1);
  std::array<std::size_t, 3> optional_triplet(const char* x, const char* y, const char* z) const;

  CsvTableReader table_;
  std::size_t t_;
  std::array<std::size_t, 3> gyro_;
  std::array<std::size_t, 3> accel_;
  std::array<std::size_t, 3> mag_;
  std::vector<double> row_;
  TimeColumnOrder time_order_{TimeColumnOrder::Rule::strictly_increasing};
};

/// Every sample of a log, for the commands that need the whole of it (calibration, emulation).
/// Throws IoError as SampleLogReader does. With cut_row, receives cut_last_row()'s diagnostic.
std::vector<ImuSample> read_sample_log(const std::string& path, std::string* cut_row = nullptr);

}  // namespace imutrack
