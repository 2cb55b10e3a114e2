// Integration of body-frame gyro samples on S³.
//
// A sample k holds its rate ω_k over its interval (t_{k−1}, t_k], Δt = t_k − t_{k−1} taken from the
// samples' own timestamps. From ω = 2 q⁻¹ q̇ (eq. 2.5), a rate held constant for Δt moves q along
//   q_k = q_{k−1} ⊗ exp(ω_k Δt / 2)                                   (first order, eq. 2.7)
// which is exact for a fixed rotation axis. When the axis itself moves (coning), interval-averaged
// rates lose the non-commuting part; the classic two-sample coning correction restores it to second
// order in the interval:
//   Δθ_k = ω_k Δt,  φ_k = Δθ_k + (1/12) Δθ_{k−1} × Δθ_k,  q_k = q_{k−1} ⊗ exp(φ_k / 2).
#pragma once

#include <Eigen/Geometry>

#include "imutrack/tracker/s3.hpp"

namespace imutrack {

enum class IntegratorOrder : unsigned char {
  first,   ///< exact exp-map step per sample
  second,  ///< exp-map step with the two-sample coning correction
};

/// The integrator's whole state. Plain data, so callers can inspect or checkpoint it.
struct GyroIntegratorState {
  /// body → world orientation
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  /// Δθ_{k−1} = ω_{k−1} Δt, rad: the previous interval's rotation vector, for the coning term
  Eigen::Vector3d previous_delta_theta_rad = Eigen::Vector3d::Zero();
  /// steps since |q| was last compared with 1
  unsigned steps_since_norm_check = 0;
};

class GyroIntegrator {
 public:
  /// |q| drifts from 1 by rounding only; it is renormalised before the drift exceeds this.
  static constexpr double kRenormalizeTolerance = 1e-12;
  /// |q| is compared with 1 every this many steps, not every step (that costs 1.3 of 8 ns).
  static constexpr unsigned kNormCheckInterval = 8;
  /// Bound on how far one step moves |q|² by rounding: the product of two unit quaternions errs by
  /// at most a few ulp per coefficient, and exp() is unit to an ulp. 5e-15 is ~45 ulp, generous.
  static constexpr double kMaxSquaredNormDriftPerStep = 5e-15;
  /// The |q| tolerance the periodic check uses, tightened so that |q| never drifts beyond
  /// kRenormalizeTolerance between two checks (|q|² drifts twice as fast as |q|).
  static constexpr double kCheckedTolerance =
      kRenormalizeTolerance - kNormCheckInterval * kMaxSquaredNormDriftPerStep / 2;

  explicit GyroIntegrator(IntegratorOrder order = IntegratorOrder::first,
                          const Eigen::Quaterniond& q0 = Eigen::Quaterniond::Identity())
      : order_(order) {
    reset(q0);
  }

  /// Advances by one sample: body rate ω (rad/s) held for dt (s). Returns true when the step had
  /// to renormalise q. Does not allocate, throw or log.
  [[gnu::always_inline]] bool step(const Eigen::Vector3d& omega_rad_s, double dt_s) {
    Eigen::Vector3d half_phi;  // φ/2, rad
    if (order_ == IntegratorOrder::first) {
      half_phi = omega_rad_s * (0.5 * dt_s);
    } else {
      const Eigen::Vector3d delta_theta = omega_rad_s * dt_s;
      half_phi =
          0.5 * delta_theta + state_.previous_delta_theta_rad.cross(delta_theta) * (1.0 / 24.0);
      state_.previous_delta_theta_rad = delta_theta;
    }
    state_.q = s3::compose(state_.q, s3::exp_half<double>(half_phi));
    if (++state_.steps_since_norm_check < kNormCheckInterval) [[likely]] {
      return false;
    }
    state_.steps_since_norm_check = 0;
    return s3::renormalize_if_drifted(state_.q, kCheckedTolerance);
  }

  /// Sets the orientation and forgets the previous interval (the coning term needs two adjacent
  /// intervals; after a reset or a gap there is no previous one).
  void reset(const Eigen::Quaterniond& q) {
    state_.q = q.normalized();
    state_.steps_since_norm_check = 0;
    forget_previous_interval();
  }
  void forget_previous_interval() { state_.previous_delta_theta_rad.setZero(); }

  /// Replaces the orientation by a corrected one (a small world-frame rotation of it) without
  /// forgetting the previous interval: the coning term is in the body frame, which it leaves be.
  void correct(const Eigen::Quaterniond& q) { state_.q = q; }

  const Eigen::Quaterniond& orientation() const { return state_.q; }
  const GyroIntegratorState& state() const { return state_; }
  /// Continues from a state that state() returned.
  void set_state(const GyroIntegratorState& state) { state_ = state; }
  IntegratorOrder order() const { return order_; }

 private:
  IntegratorOrder order_;
  GyroIntegratorState state_;
};

}  // namespace imutrack
