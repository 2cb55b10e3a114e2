#include "imutrack/tracker/learned_sensor.hpp"

#include <cmath>
#include <cstdio>

#include "fixed_size_products.hpp"

namespace imutrack {

namespace {

// The bias learned on top of the seed, in the calibrated axes the correction learns it in:
// bias_raw = seed + T⁻¹ offset (DriftCorrection::correct), so offset = T (bias_raw − seed).
Eigen::Vector3d bias_offset(const LearnedSensor& learned, const TrackerParams& params) {
  return detail::times(params.gyro_matrix, learned.gyro_bias_rad_s - params.gyro_bias_rad_s);
}

std::string not_a_sigma(const char* field, double value) {
  if (std::isfinite(value) && value >= 0) return {};
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return std::string(field) + ": expected a finite value of 0 or more, got " + text;
}

}  // namespace

LearnedSensor learned_sensor(const TrackerState& state) {
  const DriftCorrectionState& c = state.correction;
  return {state.gyro_bias_rad_s, std::sqrt(c.bias.variance), std::sqrt(c.rest.gyro_noise_variance),
          c.heading.scale_error, std::sqrt(c.heading.scale_variance)};
}

std::string why_not_start_from(const LearnedSensor& learned, const TrackerParams& params) {
  if (!params.drift.estimate_bias)
    return "drift.estimate_bias: off, so the bias is the parameters' and nothing learned applies";
  if (!learned.gyro_bias_rad_s.allFinite()) return "gyro_bias_rad_s: expected finite values";
  for (const auto& [field, value] : {std::pair{"bias_sigma_rad_s", learned.bias_sigma_rad_s},
                                     std::pair{"gyro_noise_rad_s", learned.gyro_noise_rad_s},
                                     std::pair{"gyro_scale_sigma", learned.gyro_scale_sigma}}) {
    if (std::string why = not_a_sigma(field, value); !why.empty()) return why;
  }
  if (!std::isfinite(learned.gyro_scale_error)) return "gyro_scale_error: expected a finite value";
  // A little beyond the limit passes: the offset went through T⁻¹ and back.
  const double limit = params.drift.bias_limit_rad_s * (1 + 1e-9);
  if (bias_offset(learned, params).cwiseAbs().maxCoeff() > limit) {
    char limit_text[32];
    std::snprintf(limit_text, sizeof limit_text, "%g", params.drift.bias_limit_rad_s);
    return std::string(
               "gyro_bias_rad_s: further from the parameters' bias than "
               "drift.bias_limit_rad_s (") +
           limit_text + " rad/s) allows";
  }
  return {};
}

void start_from(Tracker& tracker, const LearnedSensor& learned) {
  TrackerState state = tracker.state();
  DriftCorrectionState& c = state.correction;
  c.bias.offset_rad_s = bias_offset(learned, tracker.params());
  c.bias.variance = learned.bias_sigma_rad_s * learned.bias_sigma_rad_s;
  c.rest.gyro_noise_variance = learned.gyro_noise_rad_s * learned.gyro_noise_rad_s;
  c.heading.scale_error = learned.gyro_scale_error;
  c.heading.scale_variance = learned.gyro_scale_sigma * learned.gyro_scale_sigma;
  c.heading.scale_covariance = 0;
  state.gyro_bias_rad_s = learned.gyro_bias_rad_s;
  state.estimate.bias_rad_s = learned.gyro_bias_rad_s;
  state.estimate.bias_sigma_rad_s = learned.bias_sigma_rad_s;
  tracker.set_state(state);
}

}  // namespace imutrack
