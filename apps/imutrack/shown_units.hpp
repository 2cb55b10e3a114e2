// How the command line shows a quantity to a person (docs/conventions.md, "What a person reads"):
// angles in degrees, angular rates and gyro biases in °/s to 3 decimals, the same in demo,
// watch, replay's summary and the web view. Files and messages keep SI (rad/s).
#pragma once

#include <numbers>

namespace imutrack::cli {

inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;

/// An angular rate or gyro bias as shown: rad/s to °/s.
constexpr double shown_deg_s(double rad_s) {
  return rad_s * kDegPerRad;
}

}  // namespace imutrack::cli
