// The correction interval's gains are made anew only when the interval changes: gains made for
// one interval serve another within this fraction of it (a 1% error in a time constant is far
// below what tuning can tell), so a jittery clock does not remake them every correction.
#pragma once

#include <cmath>

namespace imutrack {

inline constexpr double kCorrectionIntervalTolerance = 0.01;

/// Gains made for made_for_s (s; 0: none yet) serve interval_s as they are.
inline bool interval_fits(double interval_s, double made_for_s) {
  return std::abs(interval_s - made_for_s) <= kCorrectionIntervalTolerance * made_for_s;
}

}  // namespace imutrack
