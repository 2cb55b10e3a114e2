#include "imutrack/logs/movement_segments.hpp"

#include <cmath>

#include "imutrack/logs/csv_numbers.hpp"
#include "imutrack/logs/csv_table_reader.hpp"

namespace imutrack {

std::vector<TimeSegment> read_movement_segments(const std::string& path) {
  CsvTableReader table(path, "a segment list with columns t_start_s,t_end_s");
  const std::size_t begin = table.require_column("t_start_s");
  const std::size_t end = table.require_column("t_end_s");
  std::vector<double> row(table.columns().size());
  std::vector<TimeSegment> segments;
  while (table.next_row(row)) {
    if (!std::isfinite(row[begin])) throw table.field_error(begin, "expected a finite time");
    if (!(row[end] > row[begin]) || !std::isfinite(row[end])) {
      throw table.field_error(
          end, "expected a finite time after t_start_s " + format_shortest(row[begin]));
    }
    segments.push_back({row[begin], row[end]});
  }
  return segments;
}

}  // namespace imutrack
