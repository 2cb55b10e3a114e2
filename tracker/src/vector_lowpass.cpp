#include "imutrack/tracker/vector_lowpass.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace imutrack {

void VectorLowpass::set_interval(double dt_s, double tau_s) {
  // Bilinear transform with the cut-off pre-warped; kept below Nyquist for long intervals.
  const double fc_hz = std::numbers::sqrt2 / (2 * std::numbers::pi * tau_s);
  const double k = std::tan(std::numbers::pi * std::min(fc_hz * dt_s, 0.49));
  const double norm = 1 / (1 + std::numbers::sqrt2 * k + k * k);
  b0 = k * k * norm;
  b1 = 2 * b0;
  b2 = b0;
  a1 = 2 * (k * k - 1) * norm;
  a2 = (1 - std::numbers::sqrt2 * k + k * k) * norm;
}

}  // namespace imutrack
