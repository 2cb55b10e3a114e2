#include "imutrack/tracker/vector_lowpass.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace imutrack {

void VectorLowpass::set_interval(double dt_s, double tau_s) {
  // Bilinear transform with the cut-off pre-warped; kept below Nyquist for long intervals. The
  // drift correction's u is about 0.005: a series (left out: 17u⁷/315, a relative 1e-9 below
  // u = 0.05) spares libm when a jittery clock changes the interval every time.
  const double fc_hz = std::numbers::sqrt2 / (2 * std::numbers::pi * tau_s);
  const double u = std::numbers::pi * std::min(fc_hz * dt_s, 0.49);
  const double u2 = u * u;
  const double k = u < 0.05 ? u * (1 + u2 * (1.0 / 3 + u2 * (2.0 / 15))) : std::tan(u);
  const double norm = 1 / (1 + std::numbers::sqrt2 * k + k * k);
  b0 = k * k * norm;
  b1 = 2 * b0;
  b2 = b0;
  a1 = 2 * (k * k - 1) * norm;
  a2 = (1 - std::numbers::sqrt2 * k + k * k) * norm;
}

}  // namespace imutrack
