#include "imutrack/tracker/inclination_correction.hpp"

#include <algorithm>
#include <cmath>

#include "fixed_size_products.hpp"
#include "small_angles.hpp"

namespace imutrack {

ForceNormTest::ForceNormTest(const DriftCorrectionParams& p)
    : norm2_min(std::pow(std::max(p.gravity_m_s2 - p.accel_reject_m_s2, 0.0), 2)),
      norm2_max(std::pow(p.gravity_m_s2 + p.accel_reject_m_s2, 2)) {}

InclinationCorrection::InclinationCorrection(const DriftCorrectionParams& p)
    : norm_test_(p), tau_accel_s_(p.tau_accel_s), reject_max_s_(p.accel_reject_max_s) {}

Eigen::Vector3d InclinationCorrection::correct(InclinationState& s,
                                               const Eigen::Matrix3d& body_to_world,
                                               const Eigen::Vector3d& accel, double dt_s,
                                               bool& rejected) const {
  const Eigen::Vector3d world = detail::times(body_to_world, accel);
  s.error_rad = detail::small_angle_atan2(std::sqrt(world.x() * world.x() + world.y() * world.y()),
                                          world.z());
  // Accelerations that come and go are filtered out by the low-pass. One that lasts through it
  // and changes the force's norm (a lift, a launch, a centrifuge) is rejected, for at most
  // accel_reject_max_s. (A test of the force's direction against the estimated up would see the
  // estimate's own tilt, reject, let it grow and keep rejecting.) A horizontal acceleration
  // leaves the norm almost as it is (4 m/s² adds 0.78): the low-pass alone answers it, and the
  // estimate returns to the accelerometer's up within a few τ_accel after it.
  const Eigen::Vector3d f = s.accel_world.filter(world);
  if (norm_test_.accelerating(f)) {
    if (s.rejected_s < reject_max_s_) {
      s.rejected_s += dt_s;
      rejected = true;
      return Eigen::Vector3d::Zero();
    }
  } else {
    s.rejected_s = 0;
  }
  // δ_a = θ û turns the filtered up f onto +z: û θ = (f_y, −f_x, 0) θ/ρ, ρ = |f_xy|, which is
  // horizontal, so the correction cannot touch heading. θ = atan2(ρ, f_z); below 1 mrad (once
  // converged, θ is the correction of one block, tens of micro-radians) the series
  // θ/ρ = (1/f_z)(1 − r/3 + r²/5), r = ρ²/f_z² = tan²θ, is exact to rounding (left out:
  // r³/7 < 2e-19) and saves the sqrt.
  const double rho2 = f.x() * f.x() + f.y() * f.y();
  double theta_over_rho;
  if (f.z() > 0 && rho2 < 1e-6 * f.z() * f.z()) [[likely]] {
    const double inv_fz = 1 / f.z();
    const double r = rho2 * (inv_fz * inv_fz);
    theta_over_rho = inv_fz * (1 + r * (-1.0 / 3 + r * (1.0 / 5)));
  } else if (rho2 > 0) {
    const double rho = std::sqrt(rho2);
    theta_over_rho = std::atan2(rho, f.z()) / rho;
  } else {
    return Eigen::Vector3d::Zero();  // exactly level (or exactly upside down: no axis to use)
  }
  s.correction_rad = Eigen::Vector3d(f.y(), -f.x(), 0.0) * theta_over_rho;
  return s.correction_rad;
}

}  // namespace imutrack
