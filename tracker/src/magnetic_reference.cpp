#include "imutrack/tracker/magnetic_reference.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "imutrack/tracker/estimate.hpp"
#include "lowpass_gain.hpp"

namespace imutrack {

namespace {
constexpr double kDegToRad = std::numbers::pi / 180.0;
}  // namespace

MagneticReference::MagneticReference(const DriftCorrectionParams& p)
    : norm_reject_(p.mag_norm_reject),
      sin_dip_reject_(std::sin(p.mag_dip_reject_deg * kDegToRad)),
      undisturbed_min_s_(p.mag_undisturbed_min_s),
      reject_max_s_(p.mag_reject_max_s),
      turning2_(p.rest_gyro_rad_s * p.rest_gyro_rad_s),
      tau_reference_s_(p.tau_mag_reference_s),
      tau_test_s_(p.tau_mag_test_s) {}

void MagneticReference::set_interval(double interval_s) {
  reference_gain_ = detail::lowpass_gain(interval_s, tau_reference_s_);
  test_gain_ = detail::lowpass_gain(interval_s, tau_test_s_);
}

void MagneticReference::start(MagReferenceState& s, double norm, double sin_dip) {
  s.norm = norm;
  s.sin_dip = sin_dip;
  s.valid = true;
}

bool MagneticReference::usable(MagReferenceState& s, double norm, double sin_dip,
                               const Eigen::Vector3d& gyro_mean, double dt_s, std::uint32_t& flags,
                               std::uint32_t& events) const {
  // Low-passed, the noise of single readings (and the scatter a lagging magnetometer shows while
  // turning fast) averages out, a disturbance lasts.
  if (s.test_started) {
    s.norm_lowpass += test_gain_ * (norm - s.norm_lowpass);
    s.sin_dip_lowpass += test_gain_ * (sin_dip - s.sin_dip_lowpass);
  } else {
    s.norm_lowpass = norm;
    s.sin_dip_lowpass = sin_dip;
    s.test_started = true;
  }
  if (!agrees_with(s.norm, s.sin_dip, s.norm_lowpass, s.sin_dip_lowpass)) {
    s.undisturbed_s = 0;
    if (!field_moved_here(s, norm, sin_dip, gyro_mean, dt_s)) {
      s.rejected_s += dt_s;
      flags |= kStatusMagRejected;
      return false;
    }
    s.norm = s.candidate_norm;
    s.sin_dip = s.candidate_sin_dip;
    s.undisturbed_s = undisturbed_min_s_;
    events |= kStatusMagReferenceReset;
  } else if (s.rejected_s > 0 && s.undisturbed_s < undisturbed_min_s_) {
    // Within a disturbance, readings that pass by chance come in short runs: the field must
    // agree for mag_undisturbed_min_s before it is used again.
    s.undisturbed_s += dt_s;
    s.rejected_s += dt_s;
    flags |= kStatusMagRejected;
    return false;
  }
  s.rejected_s = 0;
  s.candidate_s = 0;
  s.norm += reference_gain_ * (norm - s.norm);
  s.sin_dip += reference_gain_ * (sin_dip - s.sin_dip);
  return true;
}

bool MagneticReference::field_moved_here(MagReferenceState& s, double norm, double sin_dip,
                                         const Eigen::Vector3d& gyro_mean, double dt_s) const {
  // Agreeing with itself while the sensor turns, so that a magnet carried along, whose field's
  // norm changes as the sensor turns, cannot pass. Checked against a candidate learned like the
  // reference.
  const double k = reference_gain_;
  if (agrees_with(s.candidate_norm, s.candidate_sin_dip, s.norm_lowpass, s.sin_dip_lowpass)) {
    if (gyro_mean.squaredNorm() > turning2_) s.candidate_s += dt_s;
    s.candidate_norm += k * (norm - s.candidate_norm);
    s.candidate_sin_dip += k * (sin_dip - s.candidate_sin_dip);
  } else {
    s.candidate_norm = norm;
    s.candidate_sin_dip = sin_dip;
    s.candidate_s = 0;
  }
  return s.candidate_s >= reject_max_s_;
}

bool MagneticReference::agrees_with(double norm_reference, double sin_dip_reference, double norm,
                                    double sin_dip) const {
  // The dip is compared through its sine: to first order a dip change Δ moves it by cos(dip) Δ.
  const double cos_dip_reference =
      std::sqrt(std::max(1 - sin_dip_reference * sin_dip_reference, 0.0));
  return std::abs(norm - norm_reference) <= norm_reject_ * norm_reference &&
         std::abs(sin_dip - sin_dip_reference) <= sin_dip_reject_ * cos_dip_reference;
}

}  // namespace imutrack
