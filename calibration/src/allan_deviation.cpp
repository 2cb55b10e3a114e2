#include "imutrack/calibration/allan_deviation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>

namespace imutrack {

std::vector<std::size_t> log_spaced_cluster_sizes(std::size_t n, std::size_t per_decade) {
  std::vector<std::size_t> out;
  if (n < 3) return out;
  const std::size_t max_m = (n - 1) / 2;
  const double step = std::pow(10.0, 1.0 / static_cast<double>(per_decade));
  for (double m = 1.0; m <= static_cast<double>(max_m); m *= step) {
    const auto k = static_cast<std::size_t>(std::llround(m));
    if (out.empty() || k != out.back()) out.push_back(k);
  }
  return out;
}

AllanCurve overlapping_allan_deviation(std::span<const double> rate, double tau0_s,
                                       std::span<const std::size_t> cluster_sizes) {
  const std::size_t n = rate.size();
  // θ of the signal less its mean: the deviation does not change, the rounding does.
  const double mean =
      n ? std::accumulate(rate.begin(), rate.end(), 0.0) / static_cast<double>(n) : 0.0;
  std::vector<double> theta(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) theta[i + 1] = theta[i] + (rate[i] - mean) * tau0_s;
  AllanCurve curve;
  for (const std::size_t m : cluster_sizes) {
    if (m == 0 || 2 * m > n) continue;
    const std::size_t terms = n + 1 - 2 * m;
    // Four partial sums: the compiler may not reorder one floating-point sum, and a single chain
    // of additions would bound the loop at one term per add latency.
    const double* a = theta.data();
    const double* b = a + m;
    const double* c = a + 2 * m;
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
    std::size_t k = 0;
    for (; k + 4 <= terms; k += 4) {
      const double d0 = c[k] - 2.0 * b[k] + a[k], d1 = c[k + 1] - 2.0 * b[k + 1] + a[k + 1];
      const double d2 = c[k + 2] - 2.0 * b[k + 2] + a[k + 2],
                   d3 = c[k + 3] - 2.0 * b[k + 3] + a[k + 3];
      s0 += d0 * d0, s1 += d1 * d1, s2 += d2 * d2, s3 += d3 * d3;
    }
    for (; k < terms; ++k) {
      const double d = c[k] - 2.0 * b[k] + a[k];
      s0 += d * d;
    }
    const double sum = (s0 + s1) + (s2 + s3);
    const double tau = static_cast<double>(m) * tau0_s;
    curve.tau_s.push_back(tau);
    curve.adev.push_back(std::sqrt(sum / (2.0 * tau * tau * static_cast<double>(terms))));
  }
  return curve;
}

NoiseParameters fit_noise_parameters(const AllanCurve& c) {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  NoiseParameters p{nan, nan, nan, nan};
  const std::size_t n = c.tau_s.size();
  if (n == 0) return p;
  if (!(c.adev.front() >= kLeastAllanDeviation)) {
    p.constant = true;
    return p;
  }
  // Local slope at point i, from its neighbours in log-log.
  const auto slope = [&](std::size_t i) {
    const std::size_t a = i == 0 ? 0 : i - 1, b = std::min(i + 1, n - 1);
    if (a == b) return nan;
    return std::log(c.adev[b] / c.adev[a]) / std::log(c.tau_s[b] / c.tau_s[a]);
  };
  double sum_n = 0, sum_k = 0;
  int count_n = 0, count_k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double s = slope(i);
    if (std::abs(s + 0.5) <= 0.2) {
      sum_n += std::log(c.adev[i] * std::sqrt(c.tau_s[i]));
      ++count_n;
    }
    if (std::abs(s - 0.5) <= 0.2) {
      sum_k += std::log(c.adev[i] * std::sqrt(3.0 / c.tau_s[i]));
      ++count_k;
    }
  }
  if (count_n) p.angle_random_walk = std::exp(sum_n / count_n);
  if (count_k) p.rate_random_walk = std::exp(sum_k / count_k);
  const auto lowest = std::min_element(c.adev.begin(), c.adev.end());
  p.bias_instability = *lowest / std::sqrt(2.0 * std::numbers::ln2 / std::numbers::pi);
  p.tau_at_minimum_s = c.tau_s[static_cast<std::size_t>(lowest - c.adev.begin())];
  return p;
}

}  // namespace imutrack
