#include "imutrack/calibration/mag_fit.hpp"

#include <ceres/ceres.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "imutrack/calibration/fit_refused.hpp"

namespace imutrack {

namespace {

constexpr double kHuberShare =
    0.03;  ///< Huber scale, of the field norm: beyond noise, below disturbances

// The symmetric matrix from its six free entries: (00, 11, 22, 01, 02, 12).
template <typename T>
Eigen::Matrix<T, 3, 3> symmetric(const T* s) {
  Eigen::Matrix<T, 3, 3> m;
  m << s[0], s[3], s[4], s[3], s[1], s[5], s[4], s[5], s[2];
  return m;
}

// |M (m − b)| − R for one reading.
struct NormResidual {
  Eigen::Vector3d reading;
  double radius;
  template <typename T>
  bool operator()(const T* bias, const T* soft, T* residual) const {
    const Eigen::Matrix<T, 3, 1> centred =
        reading.cast<T>() - Eigen::Map<const Eigen::Matrix<T, 3, 1>>(bias);
    residual[0] = (symmetric(soft) * centred).norm() - T(radius);
    return true;
  }
};

// The sphere through the readings in the least-squares sense: |m|² = 2 m·c + k, linear in (c, k).
Eigen::Vector3d sphere_centre(const std::vector<Eigen::Vector3d>& readings) {
  Eigen::MatrixXd a(readings.size(), 4);
  Eigen::VectorXd y(readings.size());
  for (std::size_t i = 0; i < readings.size(); ++i) {
    a.row(static_cast<Eigen::Index>(i)) << 2 * readings[i].transpose(), 1.0;
    y[static_cast<Eigen::Index>(i)] = readings[i].squaredNorm();
  }
  return a.colPivHouseholderQr().solve(y).head<3>();
}

double spread_of_norms(const std::vector<Eigen::Vector3d>& readings, const Eigen::Matrix3d& m,
                       const Eigen::Vector3d& b, double radius) {
  double sum = 0, sum2 = 0;
  for (const auto& r : readings) {
    const double n = (m * (r - b)).norm();
    sum += n, sum2 += n * n;
  }
  const double count = static_cast<double>(readings.size());
  return std::sqrt(std::max(0.0, sum2 / count - (sum / count) * (sum / count))) / radius;
}

// Readings that cannot be on an ellipsoid the fit could find: not finite, all zero, or all the
// same (a sensor that did not turn, a magnetometer that reports a constant).
void refuse_degenerate(const std::vector<Eigen::Vector3d>& readings) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& r : readings) {
    if (!r.allFinite()) throw FitRefused("a magnetometer reading is not finite");
    mean += r;
  }
  mean /= static_cast<double>(readings.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& r : readings) scatter += (r - mean) * (r - mean).transpose();
  const double spread = std::sqrt(
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter / static_cast<double>(readings.size()))
          .eigenvalues()[2]);
  if (mean.norm() == 0 && spread == 0) throw FitRefused("every magnetometer reading is zero");
  if (spread < kLeastMagSpread * mean.norm()) {
    throw FitRefused("the magnetometer readings do not change (they spread by " +
                     std::to_string(spread) + " about a mean of norm " +
                     std::to_string(mean.norm()) +
                     "): turn the sensor through many directions while recording");
  }
}

// The smallest eigenvalue of the mean of u uᵀ over the unit readings about a centre.
double direction_coverage(const std::vector<Eigen::Vector3d>& readings, const Eigen::Matrix3d& m,
                          const Eigen::Vector3d& b) {
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& r : readings) {
    const Eigen::Vector3d u = (m * (r - b)).normalized();
    scatter += u * u.transpose();
  }
  const double count = static_cast<double>(readings.size());
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter / count).eigenvalues()[0];
}

double mean_norm(const std::vector<Eigen::Vector3d>& readings, const Eigen::Vector3d& centre) {
  double sum = 0;
  for (const auto& r : readings) sum += (r - centre).norm();
  return sum / static_cast<double>(readings.size());
}

// Minimises the Huber-weighted |M (m − b)| − R over the bias, and over the soft iron too unless
// the fit is a sphere (M = I).
void solve_iron(const std::vector<Eigen::Vector3d>& readings, MagFit& fit) {
  double bias[3] = {fit.bias.x(), fit.bias.y(), fit.bias.z()};
  double soft[6] = {1, 1, 1, 0, 0, 0};
  ceres::Problem problem;
  for (const auto& r : readings) {
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<NormResidual, 1, 3, 6>(new NormResidual{r, fit.field_norm}),
        new ceres::HuberLoss(kHuberShare * fit.field_norm), bias, soft);
  }
  if (fit.shape == MagFitShape::sphere) problem.SetParameterBlockConstant(soft);
  ceres::Solver::Options options;
  options.logging_type = ceres::SILENT;  // what went wrong is the fit's to say
  options.max_num_iterations = 100;
  options.function_tolerance = 1e-12;
  options.parameter_tolerance = 1e-12;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  fit.converged = summary.termination_type == ceres::CONVERGENCE;
  fit.solver_message = summary.message;
  fit.bias = Eigen::Vector3d(bias[0], bias[1], bias[2]);
  fit.matrix = symmetric(soft);
}

void add_warnings(MagFit& fit) {
  if (!fit.converged) fit.warnings.push_back("the fit did not converge: " + fit.solver_message);
  if (fit.shape == MagFitShape::sphere) {
    fit.warnings.push_back("the readings span too few directions for the soft iron (coverage " +
                           std::to_string(fit.coverage) + ", at least " +
                           std::to_string(kMinMagCoverage) +
                           " needed; 0.333 is all round): fitted the hard iron only (a sphere); "
                           "turn the sensor about every axis, upside down included, for both");
  }
  if (fit.matrix.determinant() <= 0 || !fit.matrix.allFinite() || !fit.bias.allFinite()) {
    fit.warnings.push_back(
        "the fitted soft iron is not a proper matrix: the data do not fit an ellipsoid");
  }
}

}  // namespace

MagFit fit_mag_calibration(const std::vector<Eigen::Vector3d>& readings) {
  if (readings.size() < 20) {
    throw std::invalid_argument(std::to_string(readings.size()) +
                                " magnetometer readings: the fit needs at least 20, turned "
                                "through many directions");
  }
  refuse_degenerate(readings);
  MagFit fit;
  fit.readings = readings.size();
  const Eigen::Vector3d none = Eigen::Vector3d::Zero();
  fit.raw_norm_spread =
      spread_of_norms(readings, Eigen::Matrix3d::Identity(), none, mean_norm(readings, none));
  // The sphere through the readings is the start; its radius the unit the fit keeps.
  fit.bias = sphere_centre(readings);
  fit.field_norm = mean_norm(readings, fit.bias);
  fit.coverage = direction_coverage(readings, Eigen::Matrix3d::Identity(), fit.bias);
  fit.shape = fit.coverage < kMinMagCoverage ? MagFitShape::sphere : MagFitShape::ellipsoid;
  solve_iron(readings, fit);

  double sum2 = 0;
  for (const auto& r : readings) {
    const double e = (fit.matrix * (r - fit.bias)).norm() - fit.field_norm;
    sum2 += e * e;
  }
  fit.residual_rms = std::sqrt(sum2 / static_cast<double>(readings.size()));
  fit.fitted_norm_spread = spread_of_norms(readings, fit.matrix, fit.bias, fit.field_norm);
  fit.coverage = direction_coverage(readings, fit.matrix, fit.bias);
  add_warnings(fit);
  return fit;
}

std::optional<std::string> why_not_applicable(const MagFit& fit) {
  if (!fit.bias.allFinite() || !fit.matrix.allFinite() || fit.matrix.determinant() <= 0)
    return "the fit gave no proper correction (the data do not fit an ellipsoid)";
  if (!fit.converged) return "the fit did not converge (" + fit.solver_message + ")";
  if (fit.fitted_norm_spread > kMaxMagUnexplainedShare * fit.raw_norm_spread) {
    char figures[160];
    std::snprintf(figures, sizeof figures, "%.2f%% before, %.2f%% after; a fit must halve it",
                  100 * fit.raw_norm_spread, 100 * fit.fitted_norm_spread);
    return std::string("the fit explains little of how the field's norm varies (") + figures +
           "): the magnetometer is calibrated already, or the field varies where the sensor "
           "was turned (iron nearby, a gradient across the room)";
  }
  return std::nullopt;
}

}  // namespace imutrack
