// The drift correction that follows the tracker's gyro steps. It is a complementary filter on
// S³: the gyro integration is left exactly as it is, and every correction_period_s (40 ms by
// default, every sample at 0) the orientation is turned by a small world-frame rotation,
// q ← exp(δ/2) ⊗ q (eq. 2.7), never an additive update that leaves the sphere. Between
// corrections each sample only adds to a CorrectionBlock (correction_block.hpp), so the cost per
// sample hardly depends on the sensor's rate; the correction uses the block's means.
//
//   inclination  the specific force is seen in the world frame (R a, eq. 2.4), where gravity is
//                constant, and low-passed there (second-order Butterworth, cut-off √2/(2π τ_a),
//                so accelerations that come and go are attenuated 40 dB per decade). δ_a = θ û is
//                the rotation taking the filtered direction onto +z; the filter's state turns
//                with each correction, so it works as if in the gyro's own (inertial) frame.
//                û is horizontal: heading is left alone.
//   heading      δ_m = k ψ ẑ,  ψ the angle of the field's horizontal part from +y (the world
//                frame is x east, y magnetic north, z up). About the vertical only, so the
//                magnetometer cannot tilt the estimate. k is a scalar Kalman filter's gain: the
//                heading's variance grows by r/τ_m² per second, a block of T seconds measures it
//                with variance r/T. Still, k settles at T/τ_m, the complementary filter's; after
//                rejected readings the field is trusted as much as the gyro has earned. A second
//                state is the gyro's scale error about the vertical, ŝ (prior σ s): each block
//                turned by θ about the vertical adds ŝ θ to the heading error, which is turned
//                back at once, and the variances grow by θ² σ_ŝ² (with the covariance between
//                the two); the field's disagreement teaches both.
//   gyro bias    at rest (gyro and accelerometer steady for rest_min_s) a scalar Kalman filter
//                takes the block's mean rate as a measurement of the remaining bias; while
//                moving, the correction seen in the body frame, −R⁻¹ δ, is what the remaining
//                bias costs, and feeds the bias with time constant τ_b (the integral term).
//   rejection    while the low-passed specific force's norm is far from |g|, and while the field's
//                norm or dip depart from the learned ones, that sensor is not used, for a bounded
//                time; flags say so.
//
// gather() and correct() do not allocate, throw or log.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>

#include "imutrack/tracker/correction_block.hpp"
#include "imutrack/tracker/drift_correction_params.hpp"
#include "imutrack/tracker/vector_lowpass.hpp"

namespace imutrack {

/// The correction's internal state, exposed for tests and for users who want to see what the
/// filter is doing (as x-io Fusion exposes its own).
struct DriftCorrectionState {
  /// The specific force in the world frame, low-passed (τ_a): what the inclination is corrected
  /// towards, and whose norm the rejection compares with gravity.
  VectorLowpass accel_world;
  /// The readings since the last correction. Every sample adds to it: it starts a cache line
  /// (measured: straddling two cost a tenth of a 9D update, with the same instructions).
  alignas(64) CorrectionBlock block;
  Eigen::Vector3d gyro_lowpass_rad_s = Eigen::Vector3d::Zero();  ///< bias-corrected rate, LPF
  Eigen::Vector3d accel_lowpass_m_s2 = Eigen::Vector3d::Zero();  ///< body frame, LPF
  bool filters_started = false;    ///< the rest filters have their first sample
  double steady_s = 0;             ///< how long the rest conditions have held, s
  bool at_rest = false;            ///< steady for at least rest_min_s
  double gyro_noise_variance = 0;  ///< per-sample rate variance measured at rest, (rad/s)²
  Eigen::Vector3d bias_offset_rad_s = Eigen::Vector3d::Zero();  ///< learned, on top of the seed
  double bias_variance = 0;                                     ///< (rad/s)², per axis
  double accel_rejected_s = 0;  ///< how long accelerometer readings have been rejected, s
  bool mag_reference_valid = false;
  double mag_norm_reference = 0;     ///< learned field norm, the magnetometer's unit (µT)
  double mag_sin_dip_reference = 0;  ///< sine of the learned dip angle (positive: field down)
  double mag_rejected_s = 0;         ///< how long magnetometer readings have been rejected, s
  bool mag_test_started = false;     ///< the low-passes below have their first reading
  double mag_norm_lowpass = 0;       ///< the field's norm low-passed over tau_mag_test_s
  double mag_sin_dip_lowpass = 0;    ///< ... and the sine of its dip
  double mag_undisturbed_s = 0;      ///< how long the field has agreed with the reference again, s
  /// A field unlike the reference that agrees with itself: its norm, the sine of its dip, and
  /// for how long it has agreed while the sensor turned, s.
  double mag_candidate_norm = 0;
  double mag_candidate_sin_dip = 0;
  double mag_candidate_s = 0;
  /// The heading's variance, rad² (the heading correction's Kalman filter): it grows while the
  /// sensor turns and while the field is rejected, and shrinks with every reading used.
  double heading_variance_rad2 = 0;
  /// The gyro's scale error about the world vertical, learned (the filter's second state): a
  /// fraction of the angle turned, positive when the gyro reads high. The estimate is turned
  /// back by it after every block.
  double heading_scale_error = 0;
  double heading_scale_variance = 0;    ///< its variance (gyro_scale_uncertainty² at first)
  double heading_scale_covariance = 0;  ///< between the heading and it, rad
  /// The last inclination correction δ_a = θ û, rad (world frame, horizontal): the angle from the
  /// filtered measured up to the estimated one, which the correction closes.
  Eigen::Vector3d inclination_correction_rad = Eigen::Vector3d::Zero();
  /// The angle of the last block's mean specific force, in the world frame, from the vertical,
  /// rad: what the accelerometer disagrees with, linear accelerations included (x-io Fusion's
  /// acceleration error). Set whether or not the reading was used.
  double inclination_error_rad = 0;
  double heading_error_rad = 0;  ///< ψ of the last block's mean field, used or checked
  /// kStatusAtRest, kStatusAccelRejected and kStatusMagRejected as the last correction found
  /// them: every sample until the next correction carries them.
  std::uint32_t flags = 0;
  /// The correction interval the gains were last made for, s (0: none yet): the stream's, learned
  /// from its blocks (DriftCorrectionCoefficients::set_interval).
  double gains_interval_s = 0;
  /// Up (unit, body frame) as the accelerometer measured it when the rest conditions began ...
  Eigen::Vector3d rest_up_measured = Eigen::Vector3d::UnitZ();
  /// ... and as the bias-corrected gyro has turned it since: the two part when a bias changed.
  Eigen::Vector3d rest_up_predicted = Eigen::Vector3d::UnitZ();
};

/// What the parameters and the correction interval give (VQF keeps its derived coefficients apart
/// the same way). The interval's are made anew only when the interval changes.
struct DriftCorrectionCoefficients {
  /// Intervals within this fraction of the one the coefficients were made for use them as they
  /// are (a 1% error in a time constant is far below what tuning can tell).
  static constexpr double kIntervalTolerance = 0.01;

  /// (gravity_m_s2 ∓ accel_reject_m_s2)², (m/s²)²: the filtered force's squared norm outside
  /// these is an acceleration (compared squared, to spare a square root).
  double accel_norm2_min = 0, accel_norm2_max = 0;
  double sin_dip_reject = 0;       ///< sin(mag_dip_reject_deg)
  double motion_bias_rate_hz = 0;  ///< 1 / tau_motion_bias_s (0: not learned while moving), 1/s
  /// r, the field heading's noise density, rad²·s: a block of T seconds measures the heading with
  /// variance r / T (mag_heading_noise_deg² over one second).
  double heading_noise_density = 0;
  /// The heading's random walk while still, rad²/s: r / τ_mag², so that the Kalman gain settles
  /// at T / τ_mag, the complementary filter's (tau_mag_s ≤ 0: every reading taken whole).
  double heading_walk_per_s = 0;
  /// The learned vertical scale error stays within this, a fraction: three times the tolerance of
  /// an uncalibrated consumer gyro (1–3%), so that no long disturbance can run it away.
  static constexpr double kMaxHeadingScaleError = 0.1;

  // The gains below are for DriftCorrectionState::gains_interval_s.
  double rest_filter_gain = 0;    ///< first-order gain over tau_rest_filter_s
  double mag_reference_gain = 0;  ///< ... over tau_mag_reference_s
  double mag_test_gain = 0;       ///< ... over tau_mag_test_s

  explicit DriftCorrectionCoefficients(const DriftCorrectionParams& params);
  void set_interval(const DriftCorrectionParams& params, double interval_s);
  /// The low-passed specific force f (m/s²) has a norm that gravity alone cannot give.
  bool accelerating(const Eigen::Vector3d& f) const {
    const double n2 = f.squaredNorm();
    return n2 > accel_norm2_max || n2 < accel_norm2_min;
  }
  /// What the heading's variance grows by, rad², over `seconds`, besides what the scale state
  /// adds while turning.
  double heading_walk(double seconds) const { return heading_walk_per_s * seconds; }
  /// The Kalman gain for a heading of variance `variance` (rad²) measured by `seconds` of field
  /// readings (variance heading_noise_density / seconds). 1 when tau_mag_s is 0.
  double heading_gain(double variance, double seconds) const {
    if (!(heading_walk_per_s > 0)) return 1.0;
    return variance * seconds / (variance * seconds + heading_noise_density);
  }
  /// Gains made for made_for_s (s; 0: none yet) serve interval_s as they are.
  static bool interval_fits(double interval_s, double made_for_s) {
    return std::abs(interval_s - made_for_s) <= kIntervalTolerance * made_for_s;
  }
};

class DriftCorrection {
 public:
  DriftCorrection() : DriftCorrection(DriftCorrectionParams{}, Eigen::Matrix3d::Identity()) {}
  /// gyro_matrix_inverse maps a rate correction (rad/s) back to raw gyro units.
  DriftCorrection(const DriftCorrectionParams& params, const Eigen::Matrix3d& gyro_matrix_inverse);

  /// One sample, after the gyro step: ω (rad/s) held for dt_s, and the calibrated readings,
  /// finite, or nullptr when absent, not finite or not used by the mode. Returns true when the
  /// readings gathered cover correction_period_s: correct() is due.
  [[gnu::always_inline]] bool gather(const Eigen::Vector3d& omega_rad_s,
                                     const Eigen::Vector3d* accel_m_s2,
                                     const Eigen::Vector3d* mag_uT, double dt_s) {
    auto& s = state_;
    if (!s.filters_started) [[unlikely]]
      start_filters(omega_rad_s, accel_m_s2);
    s.block.add(omega_rad_s, dt_s, accel_m_s2, mag_uT,
                {s.gyro_lowpass_rad_s, s.accel_lowpass_m_s2, rest_gyro_deviation2_,
                 rest_accel_deviation2_});
    return s.block.duration_s >= params_.correction_period_s;
  }

  /// The correction over what was gathered: `q` is turned in place, `bias_raw` (the tracker's
  /// gyro bias, raw units, seeded with `bias_seed_raw`) updated. Returns the status bits only
  /// this sample gets (kStatusMagReferenceReset); flags() has those every sample until the next
  /// correction carries.
  std::uint32_t correct(Eigen::Quaterniond& q, const Eigen::Vector3d& bias_seed_raw,
                        Eigen::Vector3d& bias_raw);

  /// kStatusAtRest, kStatusAccelRejected and kStatusMagRejected, as the last correction found them.
  std::uint32_t flags() const { return state_.flags; }

  /// Forgets the readings since the last correction (after a gap or a resume: the body may have
  /// turned by an unknown rotation since they were summed).
  void restart_block() { state_.block.clear(); }

  /// The heading that puts the field's horizontal part on +y (used for the initial orientation).
  static Eigen::Quaterniond align_heading(const Eigen::Quaterniond& q, const Eigen::Vector3d& mag);

  const DriftCorrectionState& state() const { return state_; }
  /// Continues from a state that state() returned, of a correction with the same parameters (the
  /// gains are made again for the interval it names).
  void set_state(const DriftCorrectionState& state);
  /// The learned bias's uncertainty, rad/s (1σ per axis).
  double bias_sigma_rad_s() const { return std::sqrt(state_.bias_variance); }

 private:
  void start_filters(const Eigen::Vector3d& omega, const Eigen::Vector3d* accel);
  void detect_rest(const CorrectionBlock& block, const Eigen::Vector3d& gyro_mean,
                   const Eigen::Vector3d* accel_mean);
  Eigen::Vector3d accel_correction(const Eigen::Matrix3d& body_to_world,
                                   const Eigen::Vector3d& accel, double dt);
  Eigen::Vector3d mag_correction(const Eigen::Matrix3d& body_to_world, const Eigen::Vector3d& mag,
                                 const Eigen::Vector3d& gyro_mean, double dt,
                                 std::uint32_t& events);
  /// The heading filter's prediction over a block that turned by gyro_mean dt: returns the
  /// heading ψ the learned scale error makes the field show, rad.
  double predict_heading(const Eigen::Matrix3d& body_to_world, const Eigen::Vector3d& gyro_mean,
                         double dt);
  /// Whether the block's field (norm, sine of its dip) may correct the heading: it agrees with the
  /// reference, and has for mag_undisturbed_min_s after a disturbance, or it has become the
  /// reference (events gets kStatusMagReferenceReset). Learns the reference from it; sets
  /// kStatusMagRejected when not.
  bool field_usable(double norm, double sin_dip, const Eigen::Vector3d& gyro_mean, double dt,
                    std::uint32_t& events);
  /// A field unlike the reference has agreed with itself for mag_reject_max_s of turning.
  bool field_moved_here(double norm, double sin_dip, const Eigen::Vector3d& gyro_mean, double dt);
  /// The heading filter's update with the field's heading psi (rad); returns the correction, rad.
  double update_heading(double psi, double expected_psi, double dt);
  /// A field of this norm and dip's sine is within the rejection limits of the reference given.
  bool agrees_with(double norm_reference, double sin_dip_reference, double norm,
                   double sin_dip) const;
  bool bias_has_stepped() const;
  void learn_bias(const Eigen::Matrix3d& body_to_world, const Eigen::Vector3d& delta,
                  const CorrectionBlock& block, const Eigen::Vector3d& gyro_mean);

  DriftCorrectionParams params_;
  DriftCorrectionCoefficients coefficients_;
  Eigen::Matrix3d gyro_matrix_inverse_ = Eigen::Matrix3d::Identity();
  bool gyro_matrix_is_identity_ = true;
  double rest_gyro2_ = 0;             ///< rest_gyro_rad_s², (rad/s)²: turning, for the field test
  double rest_gyro_deviation2_ = 0;   ///< rest_gyro_deviation_rad_s², (rad/s)²
  double rest_accel_deviation2_ = 0;  ///< rest_accel_deviation_m_s2², (m/s²)²
  DriftCorrectionState state_;
};

}  // namespace imutrack
