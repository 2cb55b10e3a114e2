// The gain of a first-order low-pass filter for one step, shared by the live correction and the
// offline smoother.
#pragma once

#include <cmath>

namespace imutrack::detail {

// −expm1(−dt/τ): exact for an input held over the step. Below dt/τ = 0.05 (the default period
// over the shortest default τ is 0.04) a series (left out: x⁵/120, a relative 5e-8) costs far
// less than libm: a jittery clock makes the gains anew at most corrections. τ ≤ 0 gives 1 (no
// filtering).
inline double lowpass_gain(double dt, double tau) {
  if (!(tau > 0)) return 1.0;
  const double x = dt / tau;
  if (x < 0.05) return x * (1 - x * (1.0 / 2 - x * (1.0 / 6 - x * (1.0 / 24))));
  return -std::expm1(-x);
}

}  // namespace imutrack::detail
