#include "imutrack/logs/query_times_reader.hpp"

namespace imutrack {

QueryTimesReader::QueryTimesReader(std::string path)
    : table_(std::move(path), "a list of query times with a column t_s"),
      t_(table_.require_column("t_s")),
      row_(table_.columns().size()) {}

bool QueryTimesReader::next(double& t_s) {
  if (!table_.next_row(row_)) return false;
  time_order_.check(table_, t_, row_[t_]);
  t_s = row_[t_];
  return true;
}

}  // namespace imutrack
