#include "imutrack/calibration/multi_position_calibration.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "imutrack/calibration/median.hpp"

namespace imutrack {

namespace {

Eigen::Vector3d mean_accel(const std::vector<ImuSample>& s, const StaticInterval& iv) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t k = iv.begin; k < iv.end; ++k) sum += *s[k].accel_m_s2;
  return sum / static_cast<double>(iv.end - iv.begin);
}

// How well the poses cover the sphere of directions: the smallest eigenvalue of the mean of
// u uᵀ over the unit up vectors (1/3 for an even spread, 0 when all lie in a plane).
double direction_coverage(const std::vector<Eigen::Vector3d>& ups) {
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& u : ups) scatter += u * u.transpose();
  scatter /= static_cast<double>(ups.size());
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvalues().minCoeff();
}

}  // namespace

MultiPositionCalibration calibrate_multi_position(
    const std::vector<ImuSample>& samples, const MultiPositionParams& p,
    const std::function<void(std::string_view stage)>& on_stage) {
  const auto stage = [&](const std::string& what) {
    if (on_stage) on_stage(what);
  };
  if (samples.size() < 100) {
    throw CalibrationDataError("only " + std::to_string(samples.size()) +
                               " samples: record a rest, then 12 or more static poses");
  }
  if (!samples.front().accel_m_s2) {
    throw CalibrationDataError(
        "the log has no accelerometer columns (ax,ay,az): the multi-position method needs them");
  }
  // 1. Static poses, with thresholds from the initial rest.
  stage("finding the static poses");
  MultiPositionCalibration out;
  out.intervals = detect_static_intervals(samples, p.static_detection);
  const std::size_t poses = out.intervals.size();
  const std::string advice =
      "hold the sensor still for 2-4 s in each of 12 or more orientations (every axis up and "
      "down), turning it by hand between them, after an initial rest of " +
      std::to_string(static_cast<int>(p.static_detection.initial_rest_s)) + " s";
  if (poses < p.min_poses) {
    throw CalibrationDataError("found " + std::to_string(poses) + " static poses, at least " +
                               std::to_string(p.min_poses) + " are needed: " + advice);
  }
  if (poses < 12) {
    out.warnings.push_back("only " + std::to_string(poses) +
                           " static poses: the fit is barely determined; " + advice);
  }

  // 2. Accelerometer.
  stage("fitting the accelerometer to " + std::to_string(poses) + " poses");
  std::vector<Eigen::Vector3d> means;
  for (const auto& iv : out.intervals) means.push_back(mean_accel(samples, iv));
  out.accel = fit_accel_to_poses(means, p.gravity_m_s2);
  if (!out.accel.converged) out.warnings.push_back("the accelerometer fit did not converge");
  for (double e : out.accel.norm_error_m_s2) {
    out.max_norm_error_fraction =
        std::max(out.max_norm_error_fraction, std::abs(e) / p.gravity_m_s2);
  }
  if (!p.raw_counts) {
    const double s = out.accel.model.scale.maxCoeff() / out.accel.model.scale.minCoeff();
    if (out.accel.model.scale.minCoeff() < 0.8 || out.accel.model.scale.maxCoeff() > 1.25 ||
        s > 1.2) {
      out.warnings.push_back(
          "accelerometer scales far from 1: if the log is in raw counts, use --raw");
    }
  }
  std::vector<Eigen::Vector3d> ups;
  for (const auto& m : means) ups.push_back(out.accel.model.correct(m).normalized());
  if (direction_coverage(ups) < 0.05) {
    out.warnings.push_back(
        "the poses' gravity directions nearly lie in a plane: scale and misalignment along the "
        "missing direction are poorly determined; add poses with that axis up and down");
  }

  // 3. Gyro bias: every static sample, robustly (raw units pass through unchanged).
  std::vector<ImuSample> rest;
  for (const auto& iv : out.intervals) {
    rest.insert(rest.end(), samples.begin() + static_cast<std::ptrdiff_t>(iv.begin),
                samples.begin() + static_cast<std::ptrdiff_t>(iv.end));
  }
  const double tau0_s = median_interval_s(samples);
  out.gyro_bias = fit_gyro_bias(rest, tau0_s);

  // 4. Gyro scale and misalignment.
  stage("fitting the gyro to " + std::to_string(poses - 1) + " turns");
  std::vector<PoseTransition> transitions;
  for (std::size_t i = 0; i + 1 < poses; ++i) {
    transitions.push_back({out.intervals[i].end, out.intervals[i + 1].begin, ups[i], ups[i + 1]});
  }
  const Eigen::Vector3d& bias = out.gyro_bias.bias_rad_s;
  if (p.raw_counts) {
    out.gyro_scale_guess = p.gyro_scale_guess
                               ? *p.gyro_scale_guess
                               : search_gyro_scale(samples, transitions, bias, 1e-7, 1.0);
  }
  out.gyro = fit_gyro_to_poses(samples, transitions, bias,
                               out.gyro_scale_guess * Eigen::Matrix3d::Identity());
  if (!out.gyro.converged) out.warnings.push_back("the gyro fit did not converge");
  if (out.gyro.rms_residual_deg > 2.0) {
    out.warnings.push_back("the gyro fit leaves " + std::to_string(out.gyro.rms_residual_deg) +
                           " deg RMS between poses: check that no turn saturated the gyro, and "
                           "that the sensor was still in every pose");
  }
  return out;
}

}  // namespace imutrack
