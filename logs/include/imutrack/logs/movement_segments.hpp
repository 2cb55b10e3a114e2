// Reads the time segments that a benchmark scores, e.g. BROAD's movement phases: header with
// t_start_s,t_end_s (other columns, such as BROAD's sample indices, are ignored), one segment per
// row, [t_start_s, t_end_s) in seconds.
#pragma once

#include <string>
#include <vector>

namespace imutrack {

struct TimeSegment {
  double begin_s = 0.0;  ///< first time inside
  double end_s = 0.0;    ///< first time after (exclusive)
  bool contains(double t) const { return t >= begin_s && t < end_s; }
};

/// Reads every segment; each must have t_end_s > t_start_s. Throws IoError naming file and line.
std::vector<TimeSegment> read_movement_segments(const std::string& path);

}  // namespace imutrack
