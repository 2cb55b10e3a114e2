#include "imutrack/calibration/gyro_bias_fit.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>

#include "imutrack/calibration/median.hpp"

namespace imutrack {

namespace {

constexpr double kWindowS = 0.1;
constexpr double kCauchyScale = 3.0;  // in standard errors of a window mean

// (window mean − b) / its standard error.
struct WindowMeanResidual {
  Eigen::Vector3d mean;
  Eigen::Vector3d inverse_error;
  template <typename T>
  bool operator()(const T* bias, T* residual) const {
    for (int i = 0; i < 3; ++i) residual[i] = (T(mean[i]) - bias[i]) * T(inverse_error[i]);
    return true;
  }
};

}  // namespace

namespace {

// The rest cut into windows of kWindowS: each one's mean rate and sample count, and the spread of
// the rates within it per axis (windows of fewer than 4 samples are left out).
struct RestWindows {
  std::vector<Eigen::Vector3d> means;
  std::vector<std::size_t> counts;
  std::vector<double> spreads[3];
};

RestWindows rest_windows(const std::vector<ImuSample>& samples) {
  RestWindows w;
  for (std::size_t i = 0; i < samples.size();) {
    std::size_t j = i;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum2 = Eigen::Vector3d::Zero();
    while (j < samples.size() && samples[j].t_s - samples[i].t_s < kWindowS) {
      sum += samples[j].gyro_rad_s;
      sum2 += samples[j].gyro_rad_s.cwiseProduct(samples[j].gyro_rad_s);
      ++j;
    }
    const auto n = static_cast<double>(j - i);
    if (j - i >= 4) {
      w.means.push_back(sum / n);
      w.counts.push_back(j - i);
      const Eigen::Vector3d var = (sum2 / n - (sum / n).cwiseProduct(sum / n)) * (n / (n - 1));
      for (int k = 0; k < 3; ++k) w.spreads[k].push_back(std::sqrt(std::max(var[k], 0.0)));
    }
    i = j;
  }
  return w;
}

// The bias that fits the window means under a Cauchy loss (a bump in the rest moves few windows),
// with its standard error; warnings when the solve or the covariance failed.
void solve_bias(const RestWindows& w, GyroBiasFit& fit) {
  double bias[3] = {0, 0, 0};
  for (const auto& m : w.means) {
    for (int k = 0; k < 3; ++k) bias[k] += m[k] / static_cast<double>(w.means.size());
  }
  ceres::Problem problem;
  for (std::size_t i = 0; i < w.means.size(); ++i) {
    const Eigen::Vector3d inverse_error =
        fit.noise_stddev_rad_s.cwiseInverse() * std::sqrt(static_cast<double>(w.counts[i]));
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<WindowMeanResidual, 3, 3>(
                                 new WindowMeanResidual{w.means[i], inverse_error}),
                             new ceres::CauchyLoss(kCauchyScale), bias);
  }
  ceres::Solver::Options options;
  options.logging_type = ceres::SILENT;  // what went wrong is the fit's to say
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = 50;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  if (!summary.IsSolutionUsable()) fit.warnings.push_back("the fit did not converge");
  fit.bias_rad_s = Eigen::Vector3d(bias[0], bias[1], bias[2]);

  ceres::Covariance::Options covariance_options;
  ceres::Covariance covariance(covariance_options);
  std::vector<std::pair<const double*, const double*>> blocks{{bias, bias}};
  double cov[9];
  if (covariance.Compute(blocks, &problem) && covariance.GetCovarianceBlock(bias, bias, cov)) {
    for (int k = 0; k < 3; ++k) fit.standard_error_rad_s[k] = std::sqrt(cov[4 * k]);
  } else {
    fit.warnings.push_back("the standard error could not be computed");
  }
}

// Windows the fit sets aside (beyond the Cauchy scale): a rest that is not static shows there.
void count_downweighted(const RestWindows& w, GyroBiasFit& fit) {
  for (std::size_t i = 0; i < w.means.size(); ++i) {
    const Eigen::Vector3d r = (w.means[i] - fit.bias_rad_s).cwiseQuotient(fit.noise_stddev_rad_s) *
                              std::sqrt(static_cast<double>(w.counts[i]));
    if (r.cwiseAbs().maxCoeff() > kCauchyScale) ++fit.windows_downweighted;
  }
  if (fit.windows_downweighted * 5 > fit.windows) {
    fit.warnings.push_back(std::to_string(fit.windows_downweighted) + " of " +
                           std::to_string(fit.windows) +
                           " windows are far from the fit: the data is not static enough to trust");
  }
}

}  // namespace

GyroBiasFit fit_gyro_bias(const std::vector<ImuSample>& samples, double tau0_s) {
  GyroBiasFit fit;
  fit.samples = samples.size();
  if (samples.size() < 20) {
    fit.warnings.push_back("only " + std::to_string(samples.size()) + " samples at rest");
    return fit;
  }
  const RestWindows windows = rest_windows(samples);
  if (windows.means.size() < 3) {
    fit.warnings.push_back("too short: fewer than 3 windows of 0.1 s");
    return fit;
  }
  // The sensor's noise: the median spread within windows (a bump moves only a few windows).
  for (int k = 0; k < 3; ++k)
    fit.noise_stddev_rad_s[k] = std::max(median(windows.spreads[k]), 1e-12);
  fit.noise_density_rad_s_sqrt_hz = fit.noise_stddev_rad_s * std::sqrt(tau0_s);
  solve_bias(windows, fit);
  fit.windows = windows.means.size();
  count_downweighted(windows, fit);
  if (samples.back().t_s - samples.front().t_s < 10.0) {
    fit.warnings.push_back("less than 10 s at rest: record longer for a precise bias");
  }
  return fit;
}

}  // namespace imutrack
