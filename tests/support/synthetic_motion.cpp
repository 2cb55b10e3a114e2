#include "support/synthetic_motion.hpp"

#include <cmath>

namespace imutrack::testing {

Eigen::Quaterniond ConingMotion::orientation(double t) const {
  const double c = std::cos(half_cone_rad / 2), s = std::sin(half_cone_rad / 2);
  return {c, s * std::cos(cone_rate_rad_s * t), s * std::sin(cone_rate_rad_s * t), 0.0};
}

Eigen::Vector3d ConingMotion::body_rate(double t) const {
  const double w = cone_rate_rad_s, b = half_cone_rad;
  return w * Eigen::Vector3d(-std::sin(b) * std::sin(w * t), std::sin(b) * std::cos(w * t),
                             -(1.0 - std::cos(b)));
}

Eigen::Vector3d ConingMotion::mean_body_rate(double t0, double t1) const {
  const double w = cone_rate_rad_s, b = half_cone_rad;
  const Eigen::Vector3d integral(std::sin(b) * (std::cos(w * t1) - std::cos(w * t0)),
                                 std::sin(b) * (std::sin(w * t1) - std::sin(w * t0)),
                                 -(1.0 - std::cos(b)) * w * (t1 - t0));
  return integral / (t1 - t0);
}

std::vector<ImuSample> coning_samples(const ConingMotion& motion, double rate_hz,
                                      double duration_s) {
  const auto count = static_cast<std::size_t>(std::llround(duration_s * rate_hz));
  std::vector<ImuSample> samples(count + 1);
  for (std::size_t k = 0; k <= count; ++k) {
    // Times as k / rate, not accumulated, so they carry no rounding drift.
    samples[k].t_s = static_cast<double>(k) / rate_hz;
    samples[k].gyro_rad_s =
        k == 0 ? motion.body_rate(0.0) : motion.mean_body_rate(samples[k - 1].t_s, samples[k].t_s);
  }
  return samples;
}

std::vector<double> jittered_times(std::size_t count, double period_s, double jitter,
                                   std::size_t gap_every, double gap_s, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> factor(1.0 - jitter, 1.0 + jitter);
  std::vector<double> t(count);
  for (std::size_t k = 1; k < count; ++k) {
    const bool gap = gap_every != 0 && k % gap_every == 0;
    t[k] = t[k - 1] + (gap ? gap_s : period_s * factor(rng));
  }
  return t;
}

}  // namespace imutrack::testing
