#include "imutrack/tracker/gyro_saturation.hpp"

#include <cmath>

namespace imutrack {

// Called for a reading that may be at the limit: the range is known, an axis repeats a large
// reading, or a run of repeats is being counted. largest_rad_s is that of the readings before.
bool GyroSaturation::test(GyroSaturationState& s, const Eigen::Vector3d& raw) const {
  bool at_limit = false;
  s.repeating = false;
  for (int i = 0; i < 3; ++i) {
    const double a = std::abs(raw[i]);
    const bool repeated = s.any_reading && raw[i] == s.previous_rad_s[i] && a >= kFlatTopMinRadS;
    s.repeats[i] = repeated
                       ? static_cast<unsigned char>(s.repeats[i] < 255 ? s.repeats[i] + 1 : 255)
                       : static_cast<unsigned char>(0);
    s.repeating = s.repeating || repeated;
    const bool flat_top = s.repeats[i] + 1u >= kFlatTopReadings && a >= s.largest_rad_s[i];
    at_limit = at_limit || flat_top || (limit_rad_s_ > 0 && a >= limit_rad_s_);
  }
  return at_limit;
}

}  // namespace imutrack
