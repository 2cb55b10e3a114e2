// Orientation error against a reference, with the definitions of the BROAD benchmark (Laidig et
// al., Data 2021): the error expressed in the world frame, e = q_est ⊗ q_ref⁻¹, split into a
// rotation about the world vertical (heading) and the remaining tilt (inclination):
//   total       = 2 acos |e_w|               (the rotation angle, 2·dist, eq. 2.9)
//   heading     = 2 atan |e_z / e_w|
//   inclination = 2 acos sqrt(e_w² + e_z²)
#pragma once

#include <Eigen/Geometry>
#include <cstdint>

namespace imutrack {

struct OrientationError {
  double total_rad = 0.0;
  double heading_rad = 0.0;
  double inclination_rad = 0.0;
};

/// Error of an estimate against a reference orientation (both body → world, unit length).
OrientationError orientation_error(const Eigen::Quaterniond& estimate,
                                   const Eigen::Quaterniond& reference);

/// RMS of the three error angles over the rows fed to it.
class RmsErrorAccumulator {
 public:
  void add(const OrientationError& e);
  std::uint64_t count() const { return count_; }
  /// RMS angles in degrees; NaN when nothing was added.
  double total_deg() const;
  double heading_deg() const;
  double inclination_deg() const;

 private:
  double rms_deg(double sum_squares) const;
  double sum_sq_total_ = 0.0;
  double sum_sq_heading_ = 0.0;
  double sum_sq_inclination_ = 0.0;
  std::uint64_t count_ = 0;
};

}  // namespace imutrack
