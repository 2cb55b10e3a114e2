#include "imutrack/replay/orientation_error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "imutrack/tracker/s3.hpp"

namespace imutrack {

OrientationError orientation_error(const Eigen::Quaterniond& estimate,
                                   const Eigen::Quaterniond& reference) {
  const Eigen::Quaterniond e = (estimate * reference.conjugate()).normalized();
  const double w = std::abs(e.w());
  const double z = std::abs(e.z());
  return {s3::rotation_angle(e), 2.0 * std::atan2(z, w),
          2.0 * std::acos(std::clamp(std::sqrt(w * w + z * z), 0.0, 1.0))};
}

void RmsErrorAccumulator::add(const OrientationError& e) {
  sum_sq_total_ += e.total_rad * e.total_rad;
  sum_sq_heading_ += e.heading_rad * e.heading_rad;
  sum_sq_inclination_ += e.inclination_rad * e.inclination_rad;
  ++count_;
}

double RmsErrorAccumulator::rms_deg(double sum_squares) const {
  if (count_ == 0) return std::numeric_limits<double>::quiet_NaN();
  return std::sqrt(sum_squares / static_cast<double>(count_)) * 180.0 / std::numbers::pi;
}

double RmsErrorAccumulator::total_deg() const {
  return rms_deg(sum_sq_total_);
}
double RmsErrorAccumulator::heading_deg() const {
  return rms_deg(sum_sq_heading_);
}
double RmsErrorAccumulator::inclination_deg() const {
  return rms_deg(sum_sq_inclination_);
}

}  // namespace imutrack
