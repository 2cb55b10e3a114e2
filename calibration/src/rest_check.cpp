#include "imutrack/calibration/rest_check.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>

#include "imutrack/calibration/median.hpp"

namespace imutrack {

namespace {

using Reading = std::optional<Eigen::Vector3d> ImuSample::*;

std::string degrees(double rad) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f°", rad * 180 / std::numbers::pi);
  return text;
}

// The mean of a reading over samples [begin, end) that have it; zero when none has.
Eigen::Vector3d mean_of(const std::vector<ImuSample>& s, std::size_t begin, std::size_t end,
                        Reading reading) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::size_t n = 0;
  for (std::size_t i = begin; i < end; ++i) {
    if (const auto& r = s[i].*reading) sum += *r, ++n;
  }
  return n ? Eigen::Vector3d(sum / static_cast<double>(n)) : sum;
}

// The component-wise median of a reading (the gyro's when `reading` is null): a centre that the
// outliers being counted do not move.
Eigen::Vector3d median_of(const std::vector<ImuSample>& s, Reading reading) {
  Eigen::Vector3d centre;
  std::vector<double> values;
  for (int axis = 0; axis < 3; ++axis) {
    values.clear();
    for (const ImuSample& x : s) {
      if (!reading)
        values.push_back(x.gyro_rad_s[axis]);
      else if (const auto& r = x.*reading)
        values.push_back((*r)[axis]);
    }
    centre[axis] = values.empty() ? 0.0 : median(values);
  }
  return centre;
}

double share_beyond(const std::vector<ImuSample>& s, const Eigen::Vector3d& mean, double bound,
                    Reading reading) {
  std::size_t beyond = 0, n = 0;
  for (const ImuSample& x : s) {
    const Eigen::Vector3d v = reading ? (x.*reading).value_or(mean) : x.gyro_rad_s;
    beyond += (v - mean).norm() > bound;
    ++n;
  }
  return static_cast<double>(beyond) / static_cast<double>(n);
}

// The angle the reading's direction turned from the first tenth of the samples to the last.
double turn_of(const std::vector<ImuSample>& s, Reading reading) {
  const std::size_t tenth = std::max<std::size_t>(1, s.size() / 10);
  const Eigen::Vector3d a = mean_of(s, 0, tenth, reading);
  const Eigen::Vector3d b = mean_of(s, s.size() - tenth, s.size(), reading);
  if (a.norm() == 0 || b.norm() == 0) return 0;
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// Whether the field at the end is nearer where a turn at `rate` would have taken it from the start
// than where it was at the start. The field in the body frame turns against the body:
// m(t) = exp(−ω t) m(0) (eq. 2.4 with q(t) = q(0) ⊗ exp(ω t / 2)).
bool field_turned_with(const std::vector<ImuSample>& s, const Eigen::Vector3d& rate) {
  const std::size_t tenth = std::max<std::size_t>(1, s.size() / 10);
  const Eigen::Vector3d start = mean_of(s, 0, tenth, &ImuSample::mag_uT);
  const Eigen::Vector3d end = mean_of(s, s.size() - tenth, s.size(), &ImuSample::mag_uT);
  const double between_s = s[s.size() - 1 - tenth / 2].t_s - s[tenth / 2].t_s;
  const Eigen::Vector3d turned =
      Eigen::AngleAxisd(-rate.norm() * between_s, rate.normalized()) * start;
  const auto angle = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::atan2(a.cross(b).norm(), a.dot(b));
  };
  return angle(end, turned) < angle(end, start);
}

std::string percent(double share) {
  char text[16];
  std::snprintf(text, sizeof text, "%.0f%%", 100 * share);
  return text;
}

}  // namespace

std::string why_not_at_rest(const std::vector<ImuSample>& s, const RestCheckParams& p) {
  if (s.empty()) return "no samples";
  Eigen::Vector3d rate = Eigen::Vector3d::Zero();
  for (const ImuSample& x : s) rate += x.gyro_rad_s;
  rate /= static_cast<double>(s.size());
  const double rate_share = share_beyond(s, median_of(s, nullptr), p.gyro_deviation_rad_s, nullptr);
  if (rate_share > p.most_outside) {
    return "the gyro varied: " + percent(rate_share) + " of the rates lie more than " +
           degrees(p.gyro_deviation_rad_s) + "/s from their median";
  }
  const bool has_accel = s.front().accel_m_s2.has_value();
  const bool has_mag = s.front().mag_uT.has_value();
  if (has_accel) {
    const Eigen::Vector3d force = median_of(s, &ImuSample::accel_m_s2);
    const double share = share_beyond(s, force, p.accel_deviation_m_s2, &ImuSample::accel_m_s2);
    if (share > p.most_outside) {
      return "the accelerometer varied: " + percent(share) + " of the readings lie more than " +
             std::to_string(p.accel_deviation_m_s2).substr(0, 3) + " m/s² from their median";
    }
    if (const double tilt = turn_of(s, &ImuSample::accel_m_s2); tilt > p.most_tilt_rad) {
      return "gravity's direction turned by " + degrees(tilt) +
             " from the start to the end: the sensor was turning (or was moved)";
    }
  }
  // What the mean rate would have turned the sensor by, were it a turn: the field shows whether
  // it did (a field may change at rest too, by a magnet or a motor nearby, but not in step with
  // the gyro).
  const double as_a_turn_rad = rate.norm() * (s.back().t_s - s.front().t_s);
  if (has_mag) {
    if (as_a_turn_rad > p.least_turn_to_check_rad && field_turned_with(s, rate)) {
      return "the magnetic field's direction turned as the mean rate would turn the sensor (" +
             degrees(as_a_turn_rad) + " in all): the sensor was turning";
    }
  } else if (rate.norm() > p.most_bias_rad_s) {
    return "the mean rate, " + degrees(rate.norm()) + "/s, is beyond the zero-rate offset of " +
           degrees(p.most_bias_rad_s) +
           "/s that MEMS gyros specify, and without a magnetometer a turn about the vertical "
           "looks the same: the sensor was turning";
  }
  return {};
}

}  // namespace imutrack
