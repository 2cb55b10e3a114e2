// Gyro bias from a rest: while the sensor does not turn, the mean gyro reading over a window is its
// bias (plus Earth's rate, 7.3e-5 rad/s at most, below what MEMS gyros resolve). The Ceres fit with
// a robust loss, for rests that are not perfectly still, is `imutrack calibrate bias` (issue 4).
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "imutrack/tracker/imu_sample.hpp"

namespace imutrack {

/// A time window [begin_s, end_s] in seconds.
struct TimeWindow {
  double begin_s = 0.0;
  double end_s = 0.0;
  bool contains(double t) const { return t >= begin_s && t <= end_s; }
};

/// Streaming mean and spread of the gyro over the samples inside a window.
class RestBiasAccumulator {
 public:
  explicit RestBiasAccumulator(TimeWindow window) : window_(window) {}

  /// Adds the sample if it lies in the window and its gyro is finite.
  void add(const ImuSample& sample);
  /// true once a sample lies after the window (the caller may stop feeding).
  bool past_window() const { return past_; }

  std::uint64_t count() const { return count_; }
  /// Mean gyro over the window, rad/s (zero if empty).
  Eigen::Vector3d mean_rad_s() const;
  /// Sample standard deviation per axis, rad/s (zero with fewer than two samples).
  Eigen::Vector3d stddev_rad_s() const;

 private:
  TimeWindow window_;
  // Welford's running mean and sum of squared deviations: stable over millions of samples.
  Eigen::Vector3d mean_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d m2_ = Eigen::Vector3d::Zero();
  std::uint64_t count_ = 0;
  bool past_ = false;
};

}  // namespace imutrack
