#include "imutrack/calibration/static_intervals.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "imutrack/calibration/median.hpp"

namespace imutrack {

namespace {

// Variance over the window centred on each sample, from running sums (O(n)).
std::vector<double> sliding_variance(const std::vector<double>& x, const std::vector<double>& t,
                                     double window_s) {
  const std::size_t n = x.size();
  std::vector<double> s1(n + 1, 0), s2(n + 1, 0), out(n, 0);
  const double mean = n ? std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(n) : 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double d = x[i] - mean;
    s1[i + 1] = s1[i] + d;
    s2[i + 1] = s2[i] + d * d;
  }
  std::size_t lo = 0, hi = 0;
  for (std::size_t i = 0; i < n; ++i) {
    while (t[i] - t[lo] > window_s / 2) ++lo;
    while (hi < n && t[hi] - t[i] <= window_s / 2) ++hi;
    const double count = static_cast<double>(hi - lo);
    const double m = (s1[hi] - s1[lo]) / count;
    out[i] = std::max(0.0, (s2[hi] - s2[lo]) / count - m * m);
  }
  return out;
}

}  // namespace

std::vector<StaticInterval> detect_static_intervals(const std::vector<ImuSample>& samples,
                                                    const StaticDetectionParams& p) {
  const std::size_t n = samples.size();
  std::vector<StaticInterval> out;
  if (n < 3) return out;
  std::vector<double> t(n), g[3], a;
  for (auto& v : g) v.resize(n);
  const bool accel = samples[0].accel_m_s2.has_value();
  if (accel) a.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = samples[i].t_s;
    for (int k = 0; k < 3; ++k) g[k][i] = samples[i].gyro_rad_s[k];
    if (accel) a[i] = samples[i].accel_m_s2 ? samples[i].accel_m_s2->norm() : 0.0;
  }
  std::vector<double> gyro_var(n, 0.0);
  for (int k = 0; k < 3; ++k) {
    const auto v = sliding_variance(g[k], t, p.window_s);
    for (std::size_t i = 0; i < n; ++i) gyro_var[i] += v[i];
  }
  const std::vector<double> accel_var =
      accel ? sliding_variance(a, t, p.window_s) : std::vector<double>();
  // The sensor's own noise: median of the measures over the initial rest.
  const auto rest_level = [&](const std::vector<double>& v) {
    std::vector<double> r;
    for (std::size_t i = 0; i < n && t[i] - t[0] <= p.initial_rest_s; ++i) r.push_back(v[i]);
    return median(std::move(r));
  };
  const double gyro_threshold = p.threshold_factor * std::max(rest_level(gyro_var), 1e-300);
  const double accel_threshold =
      accel ? p.threshold_factor * std::max(rest_level(accel_var), 1e-300) : 0;
  std::size_t i = 0;
  while (i < n) {
    const auto still = [&](std::size_t k) {
      return gyro_var[k] < gyro_threshold && (!accel || accel_var[k] < accel_threshold);
    };
    if (!still(i)) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < n && still(j)) ++j;
    if (t[j - 1] - t[i] >= p.min_duration_s) out.push_back({i, j, t[i], t[j - 1]});
    i = j;
  }
  return out;
}

}  // namespace imutrack
