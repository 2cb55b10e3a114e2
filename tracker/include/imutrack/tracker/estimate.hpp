// What the tracker says after each sample, and the flags that tell how it got there (as x-io Fusion
// exposes its internal states: a user must be able to see what the filter did with each sample).
#pragma once

#include <Eigen/Geometry>
#include <cstdint>

namespace imutrack {

/// Bits of Estimate::status. 0 means a normal, integrated sample.
enum StatusFlag : std::uint32_t {
  kStatusFirstSample = 1u << 0,  ///< starts the stream: the initial orientation, nothing integrated
  kStatusGap = 1u << 1,  ///< came after a gap longer than TrackerParams::max_gap_s; not integrated
  kStatusRejectedNonFinite = 1u << 2,  ///< refused: time or gyro not finite; state unchanged
  kStatusRejectedTime = 1u << 3,       ///< refused: time not after the previous sample's
  kStatusRenormalized = 1u << 4,       ///< |q| neared its drift tolerance and was renormalised
  kStatusInterpolated = 1u << 5,       ///< resampled between two estimates at a query time (slerp)
  kStatusOutOfRange = 1u << 6,         ///< query time outside the estimates' span; q is NaN
  kStatusResumed =
      1u << 7,  ///< first sample after the stream resumed (a reconnect): not integrated
  // The drift correction's flags. They are what its latest correction found, and every sample
  // until the next one (DriftCorrectionParams::correction_period_s) carries them, except
  // kStatusMagReferenceReset, which only the sample that made the correction does.
  kStatusAtRest = 1u << 8,  ///< rest detected (gyro and accel steady): the bias is being learned
  kStatusAccelRejected = 1u << 9,  ///< accelerometer not used: a sustained acceleration
  kStatusMagRejected = 1u << 10,  ///< magnetometer not used: norm or dip far from the learned field
  kStatusMagReferenceReset =
      1u << 11,  ///< disturbed too long: the current field became the reference
  /// refused: a calibrated rate beyond TrackerParams::max_rate_rad_s, which no IMU reports (a
  /// corrupted reading); state unchanged
  kStatusRejectedImplausible = 1u << 12,
  /// the state after this sample was not finite (it cannot be, with the readings refused above:
  /// a last resort): the last good orientation and bias were restored, and the drift correction
  /// started anew from them
  kStatusStateRestored = 1u << 13,
  /// the device's time jumped (a clock reset, a wrap, a glitch, a non-finite time): this sample
  /// was placed one sample period after the previous one and the times after it follow from
  /// there. Set by the stream's timeline (drivers' DeviceTimeline), not by the tracker.
  kStatusTimeRebased = 1u << 14,
  /// the gyro read at the end of its range on some axis (gyro_saturation.hpp): the rotation
  /// beyond it is lost. No bias and no gyro scale error are learned from its correction block.
  kStatusGyroSaturated = 1u << 15,
  /// 6D: the gyro saturated, so the heading may be off by the rotation the cut hid, and nothing
  /// can correct a 6D heading: every estimate after it carries the flag (a drift correction
  /// flag). In 9D the field measures the heading again.
  kStatusHeadingUncertain = 1u << 16,
};

inline constexpr std::uint32_t kStatusRejected =
    kStatusRejectedNonFinite | kStatusRejectedTime | kStatusRejectedImplausible;

struct Estimate {
  double t_s = 0.0;                                       ///< time of the sample, seconds
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  ///< body → world (eq. 2.4)
  Eigen::Vector3d omega_rad_s = Eigen::Vector3d::Zero();  ///< bias-corrected body rate, rad/s
  Eigen::Vector3d bias_rad_s = Eigen::Vector3d::Zero();   ///< gyro bias subtracted, rad/s
  double bias_sigma_rad_s = 0;  ///< 1σ uncertainty of the learned bias per axis, rad/s (0: fixed)
  /// Angle between the up direction the accelerometer measured (its mean over the latest
  /// correction period, DriftCorrectionParams::correction_period_s) and the estimated one,
  /// degrees (6D, 9D; 0 otherwise): what the accelerometer disagrees with, linear accelerations
  /// included (x-io Fusion's acceleration error).
  double inclination_error_deg = 0;
  /// The same for heading: the angle of the magnetometer's horizontal part from magnetic north,
  /// degrees, signed (9D; 0 otherwise).
  double heading_error_deg = 0;
  /// The gyro's scale error about the world vertical that the heading filter has learned, a
  /// fraction of the angle turned, positive when the gyro reads high (9D; 0 otherwise): what it
  /// turns the estimate back by on every turn (DriftCorrectionParams::gyro_scale_uncertainty).
  double gyro_scale_error = 0;
  std::uint32_t status = 0;    ///< StatusFlag bits
  std::uint64_t sequence = 0;  ///< 0-based index of the sample among all fed, refused ones included
};

}  // namespace imutrack
