#include "imutrack/tracker/rest_bias.hpp"

namespace imutrack {

void RestBiasAccumulator::add(const ImuSample& sample) {
  if (sample.t_s > window_.end_s) past_ = true;
  if (!window_.contains(sample.t_s) || !sample.gyro_rad_s.allFinite()) return;
  ++count_;
  const Eigen::Vector3d delta = sample.gyro_rad_s - mean_;
  mean_ += delta / static_cast<double>(count_);
  m2_ += delta.cwiseProduct(sample.gyro_rad_s - mean_);
}

Eigen::Vector3d RestBiasAccumulator::mean_rad_s() const {
  return mean_;
}

Eigen::Vector3d RestBiasAccumulator::stddev_rad_s() const {
  if (count_ < 2) return Eigen::Vector3d::Zero();
  return (m2_ / static_cast<double>(count_ - 1)).cwiseSqrt();
}

}  // namespace imutrack
