// A second-order Butterworth low-pass filter of 3-vectors, in transposed direct form II. The
// drift correction low-passes the specific force with it in the world frame, at the rate of its
// corrections; rotate_small() turns its state with the frame.
#pragma once

#include <Eigen/Geometry>

namespace imutrack {

struct VectorLowpass {
  Eigen::Vector3d s1 = Eigen::Vector3d::Zero(), s2 = Eigen::Vector3d::Zero();  ///< states
  double b0 = 0, b1 = 0, b2 = 0, a1 = 0, a2 = 0;  ///< coefficients for the interval set
  bool started = false;  ///< a first input has set the state (to its steady state)

  /// Coefficients for inputs dt_s apart, cut-off √2/(2π tau_s) (VQF's definition of a time
  /// constant for this filter). The state is kept.
  void set_interval(double dt_s, double tau_s);

  /// Filters one input, taken one interval after the previous one. The first input is output as
  /// it is (the state starts in its steady state for it).
  Eigen::Vector3d filter(const Eigen::Vector3d& x) {
    if (!started) [[unlikely]] {
      s2 = (b2 - a2) * x;
      s1 = (b1 - a1) * x + s2;
      started = true;
    }
    const Eigen::Vector3d y = b0 * x + s1;
    s1 = b1 * x - a1 * y + s2;
    s2 = b2 * x - a2 * y;
    return y;
  }

  /// Rotates the state by a small rotation vector (for a filter whose frame turned by it):
  /// v ← v + δ × v, to first order in δ.
  void rotate_small(const Eigen::Vector3d& delta) {
    s1 += delta.cross(s1);
    s2 += delta.cross(s2);
  }
};

}  // namespace imutrack
