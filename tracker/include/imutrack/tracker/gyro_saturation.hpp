// A gyro at the end of its range reads its limit whatever the body does, and the rotation beyond
// it is lost to the integration. GyroSaturation tells such readings, on any axis:
// - the device's range reached (TrackerParams::gyro_range_rad_s, the datasheet's full scale,
//   when the user gives it), or
// - a flat top: kFlatTopReadings equal readings in a row, at least kFlatTopMinRadS, and no smaller
//   than the largest the axis has shown (a sensor's limit is the largest value it can report,
//   where a steady turn read alike in a row is rarely the largest reading of the log).
// A flat top is seen at its last reading of those: the ones before are flagged only when the range
// is known.
#pragma once

#include <Eigen/Core>

namespace imutrack {

struct GyroSaturationState {
  Eigen::Vector3d previous_rad_s = Eigen::Vector3d::Zero();  ///< the last reading, raw
  Eigen::Vector3d largest_rad_s = Eigen::Vector3d::Zero();   ///< |reading| per axis, the largest
  bool any_reading = false;                                  ///< previous_rad_s is one
  /// Per axis, how many readings in a row before this one were equal to it and at least
  /// kFlatTopMinRadS (at most 255), and whether any is counting.
  unsigned char repeats[3] = {0, 0, 0};
  bool repeating = false;
};

class GyroSaturation {
 public:
  /// The narrowest full scale of MEMS gyros is ±125 °/s (2.18 rad/s): a flat top below this is a
  /// quiet sensor's repeated reading, not a limit.
  static constexpr double kFlatTopMinRadS = 2.0;
  /// Equal readings that make a flat top: three. Two are not enough: real sensors repeat a large
  /// reading once without being at their limit (the BROAD trials' gyro does, on one axis at a
  /// time, at the top of fast turns: five times in nine trials).
  static constexpr unsigned kFlatTopReadings = 3;
  /// A reading within this fraction of gyro_range_rad_s is at the limit (a 16-bit sensor's
  /// largest reading is 1/32768 short of its full scale).
  static constexpr double kRangeTolerance = 1e-3;

  /// range_rad_s: the device's full scale (0: unknown, flat tops only).
  explicit GyroSaturation(double range_rad_s)
      : limit_rad_s_(range_rad_s > 0 ? range_rad_s * (1 - kRangeTolerance) : 0) {}

  /// Whether the raw reading `raw` (rad/s) is at the limit. The common case, a reading unlike
  /// the one before on every axis with no range given, is a comparison and a maximum.
  [[gnu::always_inline]] bool saturated(GyroSaturationState& s, const Eigen::Vector3d& raw) const {
    const Eigen::Vector3d a = raw.cwiseAbs();
    // (& and |, not && and ||: one unpredictable branch instead of six)
    const bool candidate = (limit_rad_s_ > 0) | s.repeating |
                           ((raw.x() == s.previous_rad_s.x()) & (a.x() >= kFlatTopMinRadS)) |
                           ((raw.y() == s.previous_rad_s.y()) & (a.y() >= kFlatTopMinRadS)) |
                           ((raw.z() == s.previous_rad_s.z()) & (a.z() >= kFlatTopMinRadS));
    bool at_limit = false;
    if (candidate) [[unlikely]]
      at_limit = test(s, raw);
    s.largest_rad_s = s.largest_rad_s.cwiseMax(a);
    s.previous_rad_s = raw;
    s.any_reading = true;
    return at_limit;
  }

 private:
  bool test(GyroSaturationState& s, const Eigen::Vector3d& raw) const;

  double limit_rad_s_;
};

}  // namespace imutrack
