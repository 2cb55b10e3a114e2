// Parameters of the drift correction that follows each gyro step (drift_correction.hpp): which
// sensors correct the orientation, how fast, when a reading is ignored, and how the gyro bias is
// learned. Every field has its unit and its default; the defaults are the same for every sensor
// and recording (set on BROAD trials 02 and 07, never per trial, and checked unchanged on all
// nine BROAD trials in recordings/broad/; docs/replay.md, "Choosing parameters").
#pragma once

namespace imutrack {

/// What corrects the gyro's drift.
enum class TrackingMode : unsigned char {
  gyro,       ///< none: the gyro integrated on S³ alone (heading and inclination drift)
  six_d,      ///< + accelerometer: inclination held to gravity; heading drifts slowly
  nine_d,     ///< + magnetometer: heading held to the horizontal magnetic field
  automatic,  ///< the richest the first sample's columns allow (resolved at the first sample)
};

/// "gyro", "6d", "9d" or "auto": how commands, reports and metadata spell a mode.
constexpr const char* tracking_mode_name(TrackingMode mode) {
  switch (mode) {
    case TrackingMode::gyro:
      return "gyro";
    case TrackingMode::six_d:
      return "6d";
    case TrackingMode::nine_d:
      return "9d";
    case TrackingMode::automatic:
      return "auto";
  }
  return "?";
}

struct DriftCorrectionParams {
  /// Time constant of the inclination correction, s: the tilt error decays as exp(−t/τ). Longer
  /// trusts the gyro more and linear accelerations less. Default 3 s.
  double tau_accel_s = 3.0;
  /// Time constant of the heading correction, s, about the world vertical only. Longer trusts
  /// the gyro more and local field distortions less. Default 20 s.
  double tau_mag_s = 20.0;

  /// The correction runs once per this long, s, on the means of the readings since it last
  /// ran; the gyro is integrated at every sample regardless. 0 corrects at every sample, which
  /// costs several times more per sample at high rates. Default 0.04 s: a seventh of the
  /// shortest time constant the correction runs (tau_mag_test_s, 0.3 s), so each of its
  /// low-passes moves by under 13% of its input per correction, and a remaining bias of 0.1°/s
  /// drifts by 0.004° between two corrections, far below the estimate's noise; the estimate is
  /// then the same as with a correction at every sample (tested), at a fraction of the cost
  /// (docs/replay.md, "Speed of the modes").
  double correction_period_s = 0.04;

  /// |g|, m/s², the norm the accelerometer should read when not accelerating. Default 9.81.
  double gravity_m_s2 = 9.81;
  /// While the norm of the specific force low-passed over tau_accel_s (the force the inclination
  /// is corrected towards) is further than this from gravity_m_s2, m/s², the inclination is not
  /// corrected: a sustained acceleration with a vertical part (a lift, a launch) would tilt it.
  /// The norm does not depend on the estimate, so an estimate's own error never triggers it.
  /// Default 2 m/s² (0.2 g): well above the 0.2 m/s² of a 2% scale error and the 0.45 m/s² that
  /// a 3 m/s² horizontal acceleration adds to the norm.
  double accel_reject_m_s2 = 2.0;
  /// Rejection lasts at most this long, s; then readings are used again whatever their norm
  /// (a scale error must not switch the correction off for good). Default 10 s.
  double accel_reject_max_s = 10.0;

  /// The magnetic field's norm and dip are learned with this time constant, s, while they agree
  /// with what was learned. Default 20 s.
  double tau_mag_reference_s = 20.0;
  /// A magnetometer reading whose norm departs from the learned one by more than this fraction
  /// is not used (iron nearby). Default 0.1.
  double mag_norm_reject = 0.1;
  /// ... or whose dip angle departs from the learned one by more than this, degrees. The dip
  /// also moves with the inclination error, which the heading must not inherit. Default 5°.
  double mag_dip_reject_deg = 5.0;
  /// The heading the field gives scatters by this much, degrees (1σ), over one second of
  /// readings: noise, and the distortion a sensor moving indoors passes through. With
  /// tau_mag_s it sets how much the heading may drift when the gyro is still: the heading
  /// correction is a Kalman filter whose gain is tau_mag_s's while the sensor does not turn, and
  /// rises with the uncertainty that turning (gyro_scale_uncertainty) and rejected readings add.
  /// Default 4°.
  double mag_heading_noise_deg = 4.0;
  /// The gyro's scale error about the world vertical, as a fraction of the angle turned: the
  /// prior 1σ of the second state of the heading's Kalman filter, which learns that error from
  /// how the field's heading moves as the sensor turns, and turns the estimate back by it after
  /// every turn, also while the field is rejected. A scale error is systematic: a sensor that
  /// keeps turning one way (a wheel, a turntable, a robot spinning on the spot) drifts in
  /// heading by it on every turn (BROAD 08's gyro reads 0.26% low), which a τ_mag of 20 s only
  /// follows with a lag; turns back and forth cancel and teach nothing. The prior sets how much
  /// evidence the learning needs before it moves: it is the residual of a good factory
  /// calibration (0.05%), since a wider one takes the field disturbances met while turning for
  /// a scale error sooner (0.1% costs BROAD's magnet trials 0.03–0.06°; docs/replay.md). The
  /// learned error still grows past it where turns show it. 0 turns the learning off. Default
  /// 0.0005.
  double gyro_scale_uncertainty = 0.0005;
  /// The norm and dip are tested low-passed over this, s. Default 0.3 s.
  double tau_mag_test_s = 0.3;
  /// Once rejected, the field must agree with the reference for this long, s, before it is used
  /// again: within a disturbance, readings that pass by chance come in short runs. Default 1 s.
  double mag_undisturbed_min_s = 1.0;
  /// A field unlike the reference that agrees with itself (within the limits above) for this
  /// long while the sensor turns, s, becomes the reference: the sensor has moved to where the
  /// field is different. A magnet carried along never does, as its field's norm and dip change
  /// as the sensor turns. Default 60 s.
  double mag_reject_max_s = 60.0;

  /// Learn the gyro bias online (at rest, and from the inclination correction while moving).
  /// Default true. The bias starts from TrackerParams::gyro_bias_rad_s (e.g. a calibration file).
  bool estimate_bias = true;
  /// Rest: the low-passed gyro rate below this, rad/s, default 0.035 (2°/s) ...
  double rest_gyro_rad_s = 0.035;
  /// ... each sample's rate within this of the low-passed one, rad/s, default 0.035 ...
  double rest_gyro_deviation_rad_s = 0.035;
  /// ... each accelerometer reading within this of the low-passed one, m/s², default 0.5 ...
  double rest_accel_deviation_m_s2 = 0.5;
  /// ... for at least this long, s. Default 1.5 s.
  double rest_min_s = 1.5;
  /// Time constant of the low-pass filters of the rest detection, s. Default 0.5 s.
  double tau_rest_filter_s = 0.5;
  /// Initial bias uncertainty, rad/s (1σ per axis). Default 0.0087 (0.5°/s); use a smaller
  /// value when the bias comes from a calibration.
  double bias_sigma_init_rad_s = 0.0087;
  /// How fast the bias may wander, rad/s per √s (random walk): the uncertainty grows by this while
  /// moving, and the rest estimate forgets old rests accordingly. Default 2e-5.
  double bias_random_walk_rad_s_sqrt_s = 2e-5;
  /// Per-sample gyro noise assumed at rest, rad/s (1σ per axis), floor of the measured one.
  /// Default 1e-4.
  double gyro_noise_floor_rad_s = 1e-4;
  /// Time constant of the bias correction from the inclination correction while moving, s (the
  /// integral term of the complementary filter). 0 disables it. Slow, because the correction
  /// while moving also answers accelerations and field distortions. Default 1000 s.
  double tau_motion_bias_s = 1000.0;
  /// The bias never moves further than this from its starting value, rad/s per axis. Default
  /// 0.035 (2°/s).
  double bias_limit_rad_s = 0.035;
};

}  // namespace imutrack
