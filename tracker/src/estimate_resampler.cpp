#include "imutrack/tracker/estimate_resampler.hpp"

#include <limits>

#include "imutrack/tracker/s3.hpp"

namespace imutrack {

void EstimateResampler::push(const Estimate& e) {
  previous_ = newest_;
  newest_ = e;
  if (count_ < 2) ++count_;
}

Estimate EstimateResampler::out_of_range(double t) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  Estimate e;
  e.t_s = t;
  e.q = Eigen::Quaterniond(nan, nan, nan, nan);
  e.omega_rad_s.setConstant(nan);
  e.bias_rad_s.setConstant(nan);
  e.status = kStatusOutOfRange;
  return e;
}

Estimate EstimateResampler::at(double t) const {
  if (count_ > 0 && t == newest_.t_s) return newest_;
  if (count_ < 2 || !(t >= previous_.t_s && t < newest_.t_s)) return out_of_range(t);
  if (t == previous_.t_s) return previous_;
  Estimate e = newest_;
  const double s = (t - previous_.t_s) / (newest_.t_s - previous_.t_s);
  e.t_s = t;
  e.q = s3::slerp(previous_.q, newest_.q, s);
  e.status |= kStatusInterpolated;
  return e;
}

}  // namespace imutrack
