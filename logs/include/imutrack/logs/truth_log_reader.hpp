// Reads a ground-truth orientation log: header t_s,qw,qx,qy,qz (q body → world, scalar first, as
// the estimates), one row per reference sample, "nan" where the reference had no valid sample.
// Time must be finite and strictly increasing; a valid quaternion must be of unit length (within
// 1e-3; it is then normalised).
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "imutrack/logs/csv_table_reader.hpp"

namespace imutrack {

struct TruthSample {
  double t_s = 0.0;
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  bool valid = false;  ///< false where the row has a nan
};

/// Truth rows one at a time, in time order: a truth log, or a bag's own orientation messages.
class TruthSource {
 public:
  virtual ~TruthSource() = default;
  /// The next row; false at the end. Throws IoError on bad input.
  virtual bool next(TruthSample& sample) = 0;
};

class TruthLogReader final : public TruthSource {
 public:
  static constexpr const char* kExpected = "a truth log with columns t_s,qw,qx,qy,qz";

  explicit TruthLogReader(std::string path);
  bool next(TruthSample& sample) override;
  const std::string& path() const { return table_.path(); }

 private:
  CsvTableReader table_;
  std::size_t t_, w_, x_, y_, z_;
  std::vector<double> row_;
  TimeColumnOrder time_order_{TimeColumnOrder::Rule::strictly_increasing};
};

}  // namespace imutrack
