#include "imutrack/logs/truth_log_reader.hpp"

#include <cmath>

#include "imutrack/logs/csv_numbers.hpp"

namespace imutrack {

namespace {
constexpr double kUnitNormTolerance = 1e-3;
}

TruthLogReader::TruthLogReader(std::string path)
    : table_(std::move(path), kExpected),
      t_(table_.require_column("t_s")),
      w_(table_.require_column("qw")),
      x_(table_.require_column("qx")),
      y_(table_.require_column("qy")),
      z_(table_.require_column("qz")),
      row_(table_.columns().size()) {}

bool TruthLogReader::next(TruthSample& s) {
  if (!table_.next_row(row_)) return false;
  time_order_.check(table_, t_, row_[t_]);
  s.t_s = row_[t_];

  s.q = Eigen::Quaterniond(row_[w_], row_[x_], row_[y_], row_[z_]);
  s.valid = s.q.coeffs().allFinite();
  if (s.valid) {
    const double norm = s.q.norm();
    if (std::abs(norm - 1.0) > kUnitNormTolerance) {
      throw table_.field_error(
          w_, "expected a unit quaternion, got one of norm " + format_shortest(norm));
    }
    s.q.coeffs() /= norm;
  }
  return true;
}

}  // namespace imutrack
