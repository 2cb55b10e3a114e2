// The drift correction's magnetic reference: the field's norm and dip as learned where the sensor
// is, and the test of each block's field against them. A field whose norm or dip departs from the
// reference (a magnet, steel nearby) is not used to correct the heading, and after a disturbance
// the field must agree again for mag_undisturbed_min_s; but a field unlike the reference that
// agrees with itself while the sensor turns for mag_reject_max_s is the field where the sensor
// now is, and becomes the reference. The tests see the norm and dip low-passed over
// tau_mag_test_s; the reference follows the accepted field over tau_mag_reference_s.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>

#include "imutrack/tracker/drift_correction_params.hpp"

namespace imutrack {

struct MagReferenceState {
  bool valid = false;          ///< learned from a first field
  double norm = 0;             ///< the learned field norm, the magnetometer's unit (µT)
  double sin_dip = 0;          ///< sine of the learned dip angle (positive: field down)
  double rejected_s = 0;       ///< how long readings have been rejected, s
  bool test_started = false;   ///< the low-passes below have their first reading
  double norm_lowpass = 0;     ///< the field's norm low-passed over tau_mag_test_s
  double sin_dip_lowpass = 0;  ///< ... and the sine of its dip
  double undisturbed_s = 0;    ///< how long the field has agreed with the reference again, s
  /// A field unlike the reference that agrees with itself: its norm, the sine of its dip, and for
  /// how long it has agreed while the sensor turned, s.
  double candidate_norm = 0;
  double candidate_sin_dip = 0;
  double candidate_s = 0;
};

class MagneticReference {
 public:
  explicit MagneticReference(const DriftCorrectionParams& params);

  /// The low-passes' gains over a correction interval of interval_s.
  void set_interval(double interval_s);

  /// The first field (norm, sine of its dip) is the reference.
  static void start(MagReferenceState& s, double norm, double sin_dip);

  /// Whether a block's field (norm, sine of its dip) may correct the heading: it agrees with the
  /// reference, and has for mag_undisturbed_min_s after a disturbance, or it has become the
  /// reference (events gets kStatusMagReferenceReset). The reference learns from a field it
  /// takes; flags get kStatusMagRejected for one it does not. gyro_mean (rad/s) tells whether
  /// the sensor turned over the block's dt_s.
  bool usable(MagReferenceState& s, double norm, double sin_dip, const Eigen::Vector3d& gyro_mean,
              double dt_s, std::uint32_t& flags, std::uint32_t& events) const;

  /// A field of this norm and dip's sine is within the rejection limits of the reference given.
  bool agrees_with(double norm_reference, double sin_dip_reference, double norm,
                   double sin_dip) const;

 private:
  /// A field unlike the reference has agreed with itself for mag_reject_max_s of turning.
  bool field_moved_here(MagReferenceState& s, double norm, double sin_dip,
                        const Eigen::Vector3d& gyro_mean, double dt_s) const;

  double norm_reject_;        ///< mag_norm_reject, a fraction of the norm
  double sin_dip_reject_;     ///< sin(mag_dip_reject_deg)
  double undisturbed_min_s_;  ///< mag_undisturbed_min_s
  double reject_max_s_;       ///< mag_reject_max_s
  double turning2_;           ///< rest_gyro_rad_s², (rad/s)²: faster is turning
  double tau_reference_s_, tau_test_s_;
  double reference_gain_ = 0;  ///< over tau_mag_reference_s, for the correction interval
  double test_gain_ = 0;       ///< over tau_mag_test_s
};

}  // namespace imutrack
