// One line of the TUM RGB-D trajectory format ("t tx ty tz qx qy qz qw"), shared by the
// orientation and truth writers: the time with fixed microseconds (what evo and the TUM tools
// print; more digits of an epoch time are the double's rounding), position 0, and the quaternion
// scalar last, as that format defines it.
#pragma once

#include <Eigen/Geometry>

#include "imutrack/logs/csv_numbers.hpp"

namespace imutrack::tum {

inline constexpr int kTimeDecimals = 6;
inline constexpr int kQuaternionDecimals = 9;
inline constexpr const char* kHeader = "# timestamp tx ty tz qx qy qz qw";

inline char* append_line(char* p, double t_s, const Eigen::Quaterniond& q) {
  p = append_fixed(p, t_s, kTimeDecimals);
  for (const double x : {0.0, 0.0, 0.0, q.x(), q.y(), q.z(), q.w()}) {
    *p++ = ' ';
    p = append_fixed(p, x, kQuaternionDecimals);
  }
  return p;
}

}  // namespace imutrack::tum
