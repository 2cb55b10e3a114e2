// Overlapping Allan deviation of a rate signal (gyro in rad/s, or accel in m/s²) and the noise
// parameters read off it (IEEE Std 952, Annex C):
//   angle random walk  N: σ(τ) = N / √τ      (slope −½), white rate noise density, unit/√Hz
//   bias instability   B: the flat minimum,  σ_min = B · √(2 ln 2 / π) ≈ 0.664 B, unit
//   rate random walk   K: σ(τ) = K √(τ / 3)  (slope +½), unit/s/√Hz
// With θ_k the integrated signal (cumulative sum times τ0), for clusters of m samples (τ = m τ0):
//   σ²(τ) = Σ_k (θ_{k+2m} − 2 θ_{k+m} + θ_k)² / (2 τ² (N − 2m)),  k = 0 .. N − 2m − 1
// which costs O(N) per τ.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace imutrack {

struct AllanCurve {
  std::vector<double> tau_s;  ///< cluster times, seconds
  std::vector<double> adev;   ///< Allan deviation at each, in the signal's unit
};

/// Cluster sizes from 1 to (n − 1) / 2, about `per_decade` per decade, without repeats.
std::vector<std::size_t> log_spaced_cluster_sizes(std::size_t n, std::size_t per_decade = 10);

/// The overlapping Allan deviation of `rate`, sampled every tau0_s seconds, at these cluster
/// sizes (each at most (rate.size() − 1) / 2).
AllanCurve overlapping_allan_deviation(std::span<const double> rate, double tau0_s,
                                       std::span<const std::size_t> cluster_sizes);

struct NoiseParameters {
  double angle_random_walk;  ///< N, unit/√Hz (gyro: rad/s/√Hz = rad/√s); NaN if no −½ region
  double bias_instability;  ///< B, unit (gyro: rad/s)
  double rate_random_walk;  ///< K, unit/s/√Hz; NaN if the curve never rises at +½
  double tau_at_minimum_s;  ///< where the curve is lowest, seconds
  /// The readings did not vary (the deviation at the shortest cluster time below
  /// kLeastAllanDeviation): N, B and K are NaN, there being no noise to measure.
  bool constant = false;
};

/// Below this, in the readings' SI unit, an Allan deviation is rounding, not noise: a sensor's
/// quantisation alone is some 1e-6 rad/s or m/s² per sample.
inline constexpr double kLeastAllanDeviation = 1e-12;

/// Least-squares fits of the ±½ slopes over the points whose local slope is within 0.2 of them,
/// and the minimum for B; all NaN (and `constant`) for readings that did not vary.
NoiseParameters fit_noise_parameters(const AllanCurve& curve);

}  // namespace imutrack
