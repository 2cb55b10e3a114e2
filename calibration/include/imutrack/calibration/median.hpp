// The median of a set of values (the upper one of the middle two for an even count): robust
// levels for noise, sample periods and rest thresholds. O(n).
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

#include "imutrack/tracker/imu_sample.hpp"

namespace imutrack {

/// Median of `values` (taken by value: it is reordered). `values` must not be empty.
inline double median(std::vector<double> values) {
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

/// The sample period as the calibrations measure it, never assume it: the median interval
/// between the samples' times, s; 0 for fewer than two samples.
inline double median_interval_s(const std::vector<ImuSample>& samples) {
  std::vector<double> dt;
  for (std::size_t k = 1; k < samples.size(); ++k)
    dt.push_back(samples[k].t_s - samples[k - 1].t_s);
  return dt.empty() ? 0.0 : median(std::move(dt));
}

}  // namespace imutrack
