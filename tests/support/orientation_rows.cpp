#include "support/orientation_rows.hpp"

#include <stdexcept>

#include "imutrack/logs/csv_table_reader.hpp"

namespace imutrack::testing {

std::vector<OrientationRow> read_orientation(const std::string& path) {
  CsvTableReader table(path, "orientation");
  if (table.columns().size() != 12)
    throw std::runtime_error(path + ": expected the 12 orientation columns");
  std::vector<double> row(table.columns().size());
  std::vector<OrientationRow> out;
  while (table.next_row(row)) {
    out.push_back({row[0], Eigen::Quaterniond(row[1], row[2], row[3], row[4]),
                   static_cast<unsigned>(row[11])});
  }
  return out;
}

}  // namespace imutrack::testing
