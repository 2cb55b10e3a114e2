// ?BIAS: the gyro's bias estimated again, from the mean of the next rest_s of samples, and applied
// only when their spread shows the sensor was still (a sensor that moved would give its motion as
// the bias). One estimate runs at a time: asking again while it runs waits for the same answer.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>

#include "imutrack/tracker/rest_bias.hpp"

namespace imutrack::daemon {

struct BiasEstimate {
  Eigen::Vector3d mean_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d stddev_rad_s = Eigen::Vector3d::Zero();
  std::uint64_t samples = 0;
  bool still = false;   ///< enough samples, each axis's spread within the limit: apply it
  std::string refusal;  ///< why not, when not
};

class BiasRequest {
 public:
  /// Fewer samples than this over the window estimate nothing.
  static constexpr std::uint64_t kMinSamples = 10;

  BiasRequest(double rest_s, double max_stddev_rad_s)
      : rest_s_(rest_s), max_stddev_rad_s_(max_stddev_rad_s) {}

  /// Asks for an estimate: its window begins at the next sample (unless one is running).
  void ask() {
    if (!rest_) pending_ = true;
  }
  bool running() const { return pending_ || rest_.has_value(); }

  /// Feeds a sample; the estimate once its window has passed (and the request is done).
  std::optional<BiasEstimate> add(const ImuSample& sample);

 private:
  BiasEstimate finish() const;

  double rest_s_;
  double max_stddev_rad_s_;
  bool pending_ = false;  ///< the window begins at the next sample
  std::optional<RestBiasAccumulator> rest_;
};

}  // namespace imutrack::daemon
