// The gyro bias from samples at rest, fitted with Ceres under a robust (Cauchy) loss.
//
// For a constant bias under white noise the means over short windows are sufficient statistics,
// so the fit runs over 0.1 s window means (each residual scaled by its own standard error) rather
// than over every sample. An hour at 1 kHz is 36,000 residuals, not 3.6 million, and a bump on the
// table only costs the few windows it touches: the Cauchy loss (scale 3σ) down-weights them.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "imutrack/tracker/imu_sample.hpp"

namespace imutrack {

struct GyroBiasFit {
  Eigen::Vector3d bias_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d standard_error_rad_s = Eigen::Vector3d::Zero();  ///< 1σ, from Ceres' covariance
  Eigen::Vector3d noise_stddev_rad_s = Eigen::Vector3d::Zero();    ///< per sample
  Eigen::Vector3d noise_density_rad_s_sqrt_hz = Eigen::Vector3d::Zero();  ///< σ √τ0 (ARW)
  std::size_t samples = 0;                                                ///< samples used
  std::size_t windows = 0;                                                ///< window means fitted
  std::size_t windows_downweighted = 0;  ///< beyond 3σ of the fit: what the robust loss ignored
  std::vector<std::string> warnings;     ///< why the result might not be trusted
};

/// Fits the bias to samples taken at rest (time increasing), sampled every tau0_s seconds.
GyroBiasFit fit_gyro_bias(const std::vector<ImuSample>& samples, double tau0_s);

}  // namespace imutrack
