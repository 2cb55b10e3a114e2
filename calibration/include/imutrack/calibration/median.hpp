// The median of a set of values (the upper one of the middle two for an even count): robust
// levels for noise, sample periods and rest thresholds. O(n).
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace imutrack {

/// Median of `values` (taken by value: it is reordered). `values` must not be empty.
inline double median(std::vector<double> values) {
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

}  // namespace imutrack
