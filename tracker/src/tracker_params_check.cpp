#include "imutrack/tracker/tracker_params_check.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "imutrack/tracker/tracker_param_table.hpp"

namespace imutrack {

namespace {

std::string number_text(double v) {
  std::ostringstream text;
  text << v;
  return text.str();
}

[[noreturn]] void refuse(std::string_view field, std::string_view expected,
                         const std::string& got) {
  throw std::invalid_argument(std::string(field) + ": expected " + std::string(expected) +
                              ", got " + got);
}

template <int N>
void check_finite(std::string_view field, const Eigen::Matrix<double, N, 1>& v) {
  if (!v.allFinite()) refuse(field, "finite numbers", "a value that is not finite");
}

// A correction matrix must be finite and invertible: the tracker inverts the gyro's, and a
// singular one maps readings onto a plane (all zeros: every estimate at rest).
void check_matrix(std::string_view field, const Eigen::Matrix3d& m) {
  if (!m.allFinite()) refuse(field, "a finite 3x3 matrix", "a value that is not finite");
  if (m.determinant() == 0 || !m.inverse().allFinite()) {
    refuse(field, "an invertible 3x3 matrix", "one of determinant " + number_text(m.determinant()));
  }
}

}  // namespace

void validate(const DriftCorrectionParams& params) {
  for (const TrackerParam& entry : kTrackerParams) {
    if (!entry.drift_number) continue;
    if (const std::string why = entry.why_not(params.*entry.drift_number); !why.empty())
      throw std::invalid_argument(why);
  }
}

void validate(const TrackerParams& p) {
  for (const TrackerParam& entry : kTrackerParams) {
    if (entry.kind != ParamKind::number) continue;
    if (const std::string why = entry.why_not(entry.value_in(p)); !why.empty())
      throw std::invalid_argument(why);
  }
  check_finite<3>("gyro_bias_rad_s", p.gyro_bias_rad_s);
  check_finite<3>("accel_bias", p.accel_bias);
  check_finite<3>("mag_bias", p.mag_bias);
  check_matrix("gyro_matrix", p.gyro_matrix);
  check_matrix("accel_matrix", p.accel_matrix);
  check_matrix("mag_matrix", p.mag_matrix);
  if (p.initial_orientation) {
    const Eigen::Quaterniond& q = *p.initial_orientation;
    if (!q.coeffs().allFinite() || std::abs(q.norm() - 1) > 1e-6) {
      refuse("initial_orientation", "a unit quaternion w, x, y, z",
             "one of norm " + number_text(q.norm()));
    }
  }
}

}  // namespace imutrack
