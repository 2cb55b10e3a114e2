#include "imutrack/tracker/tracker_params_check.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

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

void check_positive(std::string_view field, double v, std::string_view what) {
  if (!(v > 0) || std::isnan(v)) refuse(field, what, number_text(v));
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

const DriftNumber* find_drift_number(std::string_view name) {
  for (const auto& n : kDriftNumbers) {
    if (name == n.name) return &n;
  }
  return nullptr;
}

std::string drift_number_names() {
  std::string names;
  for (const auto& n : kDriftNumbers) names += std::string(names.empty() ? "" : ", ") + n.name;
  return names;
}

std::string why_not_drift_number(std::string_view name, double value) {
  if (std::isfinite(value) && value >= 0) return {};
  return std::string(name) + ": expected a finite number of 0 or more, got " + number_text(value);
}

void validate(const DriftCorrectionParams& params) {
  for (const auto& n : kDriftNumbers) {
    const std::string why = why_not_drift_number(n.name, params.*n.field);
    if (!why.empty()) throw std::invalid_argument("drift." + why);
  }
  check_positive("drift.gravity_m_s2", params.gravity_m_s2, "a norm of gravity above 0 m/s²");
}

void validate(const TrackerParams& p) {
  validate(p.drift);
  check_positive("max_gap_s", p.max_gap_s, "a time above 0 s");
  check_positive("max_rate_rad_s", p.max_rate_rad_s, "a rate above 0 rad/s");
  check_positive("max_specific_force_m_s2", p.max_specific_force_m_s2, "a force above 0 m/s²");
  check_positive("max_field_uT", p.max_field_uT, "a field above 0 µT");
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
