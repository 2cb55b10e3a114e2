// Hard and soft iron of a magnetometer, fitted with Ceres to readings taken while the sensor is
// turned through many directions. In a uniform field every corrected reading has the same norm:
//   corrected = matrix · (raw − bias),   |corrected| = field norm,
// with bias the hard iron (the sensor's offset and the fields of magnetised parts near it), and
// the symmetric matrix the soft iron (the field bent by nearby iron, and the axes' unequal gains).
// The readings lie on an ellipsoid; the fit maps it onto a sphere. The sphere's radius is the mean
// norm of the readings about the first estimate of the centre, so the corrected field keeps the
// raw unit (µT stays µT, raw counts stay counts: 9D uses the field's direction and relative norm).
//
// Robust: a Huber loss (scale 3 % of the norm) down-weights readings disturbed by a passing
// magnet or a motor. A symmetric matrix has no rotation in it: the corrected axes are the raw
// ones (a rotation of the whole field is not observable from norms alone). Turns that missed a
// direction cannot determine the soft iron along it: the fit is then the hard iron alone (the
// matrix the identity). why_not_applicable() says when a fit should not be used at all.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace imutrack {

/// What the fit could determine: the hard iron alone (a sphere, when the turns missed a direction)
/// or the hard and soft iron (an ellipsoid).
enum class MagFitShape { sphere, ellipsoid };

struct MagFit {
  MagFitShape shape = MagFitShape::ellipsoid;
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();        ///< hard iron, raw units
  Eigen::Matrix3d matrix = Eigen::Matrix3d::Identity();  ///< soft iron, symmetric, unitless
  double field_norm = 0.0;                               ///< |corrected|, raw units
  double residual_rms = 0.0;        ///< of |corrected| − field_norm, raw units
  double raw_norm_spread = 0.0;     ///< standard deviation of |raw| / mean |raw| (uncorrected)
  double fitted_norm_spread = 0.0;  ///< standard deviation of |corrected| / field_norm
  /// The directions' spread: the smallest eigenvalue of the mean of u uᵀ over the corrected unit
  /// readings u (1/3 for directions all round; near 0 when they lie in a plane).
  double coverage = 0.0;
  std::size_t readings = 0;
  bool converged = false;             ///< the solver converged (else the fit is a guess)
  std::string solver_message;         ///< what the solver said when it stopped
  std::vector<std::string> warnings;  ///< why the result might not be trusted
};

/// The least coverage that determines the soft iron along every axis (a third of an even
/// spread's): below it the turns missed a direction, and the fit is a sphere (hard iron only).
inline constexpr double kMinMagCoverage = 1.0 / 9.0;

/// Readings whose spread (the largest standard deviation about their mean) is below this share
/// of their mean's norm did not turn: a turn through 10° already spreads them by more.
inline constexpr double kLeastMagSpread = 0.01;

/// A fit is worth applying when it at least halves the spread of the field's norm. A hard iron b
/// in a field of norm B spreads the norm by about |b| / (B √3); the field's own variation where
/// the sensor was turned (iron nearby, a gradient across a room) spreads it by σ and stays after
/// the fit. Halving the spread means |b| / B ≥ 3 σ: the correction stands clear of what it was
/// estimated among. A weaker one moves the heading as much one way as the other.
inline constexpr double kMaxMagUnexplainedShare = 0.5;

/// Fits hard and soft iron to at least 20 readings. Throws std::invalid_argument for fewer, and
/// FitRefused for readings that cannot determine it (not finite, all zero, spread below
/// kLeastMagSpread).
MagFit fit_mag_calibration(const std::vector<Eigen::Vector3d>& readings);

/// Why the fit should not be applied (it did not converge, it is not a proper correction, or it
/// explains too little of the norm's spread, kMaxMagUnexplainedShare); nothing when it should.
std::optional<std::string> why_not_applicable(const MagFit& fit);

}  // namespace imutrack
