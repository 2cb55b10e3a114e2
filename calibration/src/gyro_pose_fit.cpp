#include "imutrack/calibration/gyro_pose_fit.hpp"

#include <ceres/ceres.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "imutrack/tracker/s3.hpp"

namespace imutrack {

namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

// J_r(φ): Exp(φ + δ) ≈ Exp(φ) Exp(J_r(φ) δ). Series below θ = 1e-4 rad, where the closed form
// loses its digits to cancellation.
Eigen::Matrix3d right_jacobian(const Eigen::Vector3d& phi) {
  const double t2 = phi.squaredNorm();
  const Eigen::Matrix3d k = skew(phi);
  if (t2 < 1e-8) return Eigen::Matrix3d::Identity() - 0.5 * k + (1.0 / 6.0) * k * k;
  const double t = std::sqrt(t2);
  return Eigen::Matrix3d::Identity() - (1 - std::cos(t)) / t2 * k +
         (t - std::sin(t)) / (t2 * t) * k * k;
}

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / std::numbers::pi;
}

class TransitionCost final : public ceres::SizedCostFunction<3, 9> {
 public:
  TransitionCost(const std::vector<ImuSample>& samples, const PoseTransition& transition,
                 const Eigen::Vector3d& bias)
      : samples_(samples), transition_(transition), bias_(bias) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> m(parameters[0]);
    const Eigen::Vector3d r =
        transition_residual(samples_, transition_, bias_, m, jacobians ? jacobians[0] : nullptr);
    Eigen::Map<Eigen::Vector3d> out(residuals);
    out = r;
    return r.allFinite();
  }

 private:
  const std::vector<ImuSample>& samples_;
  PoseTransition transition_;
  Eigen::Vector3d bias_;
};

double total_cost(const std::vector<ImuSample>& samples,
                  const std::vector<PoseTransition>& transitions, const Eigen::Vector3d& bias,
                  const Eigen::Matrix3d& m) {
  double cost = 0;
  for (const auto& tr : transitions) {
    cost += transition_residual(samples, tr, bias, m, nullptr).squaredNorm();
  }
  return cost;
}

}  // namespace

Eigen::Vector3d transition_residual(const std::vector<ImuSample>& samples, const PoseTransition& tr,
                                    const Eigen::Vector3d& bias, const Eigen::Matrix3d& m,
                                    double* jacobian_row_major) {
  // Δq = Π exp(ω_k Δt_k / 2) (eq. 2.5, 2.7); A = ∂(right perturbation of Δq) / ∂vec(M), built by
  // A_k = R_kᵀ A_{k−1} + J_r(φ_k) ∂φ_k/∂M with φ_k = M u_k Δt_k.
  Eigen::Quaterniond dq = Eigen::Quaterniond::Identity();
  Eigen::Matrix<double, 3, 9> a = Eigen::Matrix<double, 3, 9>::Zero();
  const bool want_jacobian = jacobian_row_major != nullptr;
  for (std::size_t k = tr.first; k <= tr.last && k > 0 && k < samples.size(); ++k) {
    const double dt = samples[k].t_s - samples[k - 1].t_s;
    const Eigen::Vector3d u = samples[k].gyro_rad_s - bias;
    const Eigen::Vector3d phi = m * u * dt;
    const Eigen::Quaterniond step = s3::exp_half<double>(0.5 * phi);
    dq = s3::compose(dq, step);
    if (want_jacobian) {
      Eigen::Matrix<double, 3, 9> dphi_dm = Eigen::Matrix<double, 3, 9>::Zero();
      for (int i = 0; i < 3; ++i) dphi_dm.block<1, 3>(i, 3 * i) = u.transpose() * dt;
      a = step.toRotationMatrix().transpose() * a + right_jacobian(phi) * dphi_dm;
    }
  }
  dq.normalize();
  // g_after = ΔRᵀ g_before: the world's up, seen from the body after the motion (eq. 2.4).
  const Eigen::Vector3d predicted = dq.toRotationMatrix().transpose() * tr.up_before;
  if (want_jacobian) {
    // ΔR → ΔR Exp(Aδ) moves the prediction by [p]× A δ; the residual by its negative.
    Eigen::Map<Eigen::Matrix<double, 3, 9, Eigen::RowMajor>> jacobian(jacobian_row_major);
    jacobian = -skew(predicted) * a;
  }
  return tr.up_after - predicted;
}

double search_gyro_scale(const std::vector<ImuSample>& samples,
                         const std::vector<PoseTransition>& transitions,
                         const Eigen::Vector3d& bias, double min_scale, double max_scale) {
  // 40 steps per decade: neighbouring scales differ by 6%, well inside the fit's basin.
  const double step = std::pow(10.0, 1.0 / 40.0);
  double best = min_scale, best_cost = INFINITY;
  for (double s = min_scale; s <= max_scale * 1.0001; s *= step) {
    const double c = total_cost(samples, transitions, bias, s * Eigen::Matrix3d::Identity());
    if (c < best_cost) {
      best_cost = c;
      best = s;
    }
  }
  return best;
}

GyroPoseFit fit_gyro_to_poses(const std::vector<ImuSample>& samples,
                              const std::vector<PoseTransition>& transitions,
                              const Eigen::Vector3d& bias, const Eigen::Matrix3d& initial) {
  Eigen::Matrix<double, 3, 3, Eigen::RowMajor> m = initial;
  ceres::Problem problem;
  for (const auto& tr : transitions) {
    problem.AddResidualBlock(new TransitionCost(samples, tr, bias), nullptr, m.data());
  }
  ceres::Solver::Options options;
  options.logging_type = ceres::SILENT;  // what went wrong is the fit's to say
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = 100;
  options.function_tolerance = 1e-14;
  options.parameter_tolerance = 1e-14;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);

  GyroPoseFit fit;
  fit.matrix = m;
  fit.converged = summary.termination_type == ceres::CONVERGENCE;
  fit.iterations = static_cast<int>(summary.iterations.size());
  double sum2 = 0;
  for (const auto& tr : transitions) {
    const Eigen::Vector3d predicted =
        tr.up_after - transition_residual(samples, tr, bias, fit.matrix, nullptr);
    const double e = angle_deg(predicted, tr.up_after);
    fit.residual_deg.push_back(e);
    sum2 += e * e;
  }
  fit.rms_residual_deg =
      transitions.empty() ? 0 : std::sqrt(sum2 / static_cast<double>(transitions.size()));
  return fit;
}

}  // namespace imutrack
