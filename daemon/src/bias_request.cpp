#include "imutrack/daemon/bias_request.hpp"

namespace imutrack::daemon {

std::optional<BiasEstimate> BiasRequest::add(const ImuSample& sample) {
  if (pending_) {
    pending_ = false;
    rest_.emplace(TimeWindow{sample.t_s, sample.t_s + rest_s_});
  }
  if (!rest_) return std::nullopt;
  rest_->add(sample);
  if (!rest_->past_window()) return std::nullopt;
  const BiasEstimate estimate = finish();
  rest_.reset();
  return estimate;
}

BiasEstimate BiasRequest::finish() const {
  BiasEstimate e;
  e.mean_rad_s = rest_->mean_rad_s();
  e.stddev_rad_s = rest_->stddev_rad_s();
  e.samples = rest_->count();
  e.still = e.samples >= kMinSamples && e.stddev_rad_s.maxCoeff() <= max_stddev_rad_s_;
  if (e.samples < kMinSamples) {
    e.refusal = "too few samples";
  } else if (!e.still) {
    e.refusal =
        "not at rest: the gyro varied more than " + std::to_string(max_stddev_rad_s_) + " rad/s";
  }
  return e;
}

}  // namespace imutrack::daemon
