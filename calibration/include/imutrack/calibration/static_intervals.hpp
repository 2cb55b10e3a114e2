// Static intervals: where the sensor did not move. A sample is static when the variance of the
// gyro (and of the accelerometer's norm, when there is one) over a sliding window stays below a
// threshold. The threshold adapts to the sensor: a multiple of the same variances measured over
// an initial rest. A run of static samples counts if it lasts long enough.
#pragma once

#include <cstddef>
#include <vector>

#include "imutrack/tracker/imu_sample.hpp"

namespace imutrack {

struct StaticDetectionParams {
  double window_s = 0.5;          ///< sliding window, seconds
  double initial_rest_s = 2.0;    ///< the log starts with at least this long at rest, seconds
  double threshold_factor = 6.0;  ///< static if variance < factor × initial-rest variance
  double min_duration_s = 1.0;    ///< shorter static runs are dropped, seconds
};

struct StaticInterval {
  std::size_t begin = 0, end = 0;  ///< sample indices, [begin, end)
  double begin_s = 0, end_s = 0;   ///< their times, seconds
};

/// Static intervals of a sample sequence (time increasing).
std::vector<StaticInterval> detect_static_intervals(const std::vector<ImuSample>& samples,
                                                    const StaticDetectionParams& params = {});

}  // namespace imutrack
