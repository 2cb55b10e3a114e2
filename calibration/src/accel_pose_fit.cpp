#include "imutrack/calibration/accel_pose_fit.hpp"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <stdexcept>

namespace imutrack {

namespace {

// Parameter block layout: misalignment α_yz, α_zy, α_zx; scale s_x, s_y, s_z; bias b_x, b_y, b_z.
template <typename T>
Eigen::Matrix<T, 3, 1> corrected(const T* p, const Eigen::Vector3d& raw) {
  const T ux = (T(raw.x()) - p[6]) * p[3];
  const T uy = (T(raw.y()) - p[7]) * p[4];
  const T uz = (T(raw.z()) - p[8]) * p[5];
  return {ux - p[0] * uy + p[1] * uz, uy - p[2] * uz, uz};
}

// g − |T K (ā − b)|, m/s²: one per pose.
struct GravityNormResidual {
  Eigen::Vector3d mean_raw;
  double gravity_m_s2;
  template <typename T>
  bool operator()(const T* p, T* residual) const {
    residual[0] = T(gravity_m_s2) - corrected(p, mean_raw).norm();
    return true;
  }
};

}  // namespace

Eigen::Matrix3d AccelPoseModel::matrix() const {
  Eigen::Matrix3d t;
  t << 1, -misalignment[0], misalignment[1], 0, 1, -misalignment[2], 0, 0, 1;
  return t * scale.asDiagonal();
}

void fit_sphere(const std::vector<Eigen::Vector3d>& points, Eigen::Vector3d& centre,
                double& radius) {
  // |p|² = 2 p·c + d with d = r² − |c|².
  Eigen::MatrixXd a(points.size(), 4);
  Eigen::VectorXd y(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    a.row(static_cast<Eigen::Index>(i)) << 2 * points[i].transpose(), 1.0;
    y[static_cast<Eigen::Index>(i)] = points[i].squaredNorm();
  }
  const Eigen::Vector4d x = a.colPivHouseholderQr().solve(y);
  centre = x.head<3>();
  radius = std::sqrt(std::max(x[3] + centre.squaredNorm(), 0.0));
}

AccelPoseFit fit_accel_to_poses(const std::vector<Eigen::Vector3d>& pose_means_raw,
                                double gravity_m_s2) {
  if (pose_means_raw.size() < 9) {
    throw std::invalid_argument("the accelerometer fit needs at least 9 static poses, got " +
                                std::to_string(pose_means_raw.size()));
  }
  Eigen::Vector3d centre;
  double radius = 0;
  fit_sphere(pose_means_raw, centre, radius);
  const double scale = radius > 0 ? gravity_m_s2 / radius : 1.0;
  double p[9] = {0, 0, 0, scale, scale, scale, centre.x(), centre.y(), centre.z()};

  ceres::Problem problem;
  for (const auto& m : pose_means_raw) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<GravityNormResidual, 1, 9>(
                                 new GravityNormResidual{m, gravity_m_s2}),
                             nullptr, p);
  }
  ceres::Solver::Options options;
  options.logging_type = ceres::SILENT;  // what went wrong is the fit's to say
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = 200;
  options.function_tolerance = 1e-14;
  options.parameter_tolerance = 1e-14;
  options.gradient_tolerance = 1e-16;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);

  AccelPoseFit fit;
  fit.model.misalignment = {p[0], p[1], p[2]};
  fit.model.scale = {p[3], p[4], p[5]};
  fit.model.bias = {p[6], p[7], p[8]};
  fit.converged = summary.termination_type == ceres::CONVERGENCE;
  fit.iterations = static_cast<int>(summary.iterations.size());
  double sum2 = 0;
  for (const auto& m : pose_means_raw) {
    const double e = fit.model.correct(m).norm() - gravity_m_s2;
    fit.norm_error_m_s2.push_back(e);
    sum2 += e * e;
  }
  fit.rms_norm_error_m_s2 = std::sqrt(sum2 / static_cast<double>(pose_means_raw.size()));
  return fit;
}

}  // namespace imutrack
