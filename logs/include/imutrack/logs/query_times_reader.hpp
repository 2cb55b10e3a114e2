// Reads query times for resampling: any CSV with a t_s column (a truth log will do), one time per
// row, in seconds, never decreasing.
#pragma once

#include <string>
#include <vector>

#include "imutrack/logs/csv_table_reader.hpp"

namespace imutrack {

class QueryTimesReader {
 public:
  explicit QueryTimesReader(std::string path);
  /// The next time; false at the end. Throws IoError naming file and line.
  bool next(double& t_s);

 private:
  CsvTableReader table_;
  std::size_t t_;
  std::vector<double> row_;
  TimeColumnOrder time_order_{TimeColumnOrder::Rule::non_decreasing};
};

}  // namespace imutrack
