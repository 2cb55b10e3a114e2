// What a tracker has learned and done, apart from the parameters it was given (VQF's rule: the
// parameters are the user's, the state the filter's, and the one is never written into the
// other). Tracker::state() copies it out, set_state() continues from it, reset() forgets it.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>

#include "imutrack/tracker/drift_correction.hpp"
#include "imutrack/tracker/drift_correction_params.hpp"
#include "imutrack/tracker/estimate.hpp"
#include "imutrack/tracker/gyro_integrator.hpp"
#include "imutrack/tracker/gyro_saturation.hpp"

namespace imutrack {

/// What the tracker has seen, for `?DEVICE`-style reports and tests.
struct TrackerCounters {
  std::uint64_t samples = 0;               ///< fed to update(), refused ones included
  std::uint64_t integrated = 0;            ///< samples whose interval was integrated
  std::uint64_t rejected_non_finite = 0;   ///< refused for a non-finite time or rate
  std::uint64_t rejected_time = 0;         ///< refused for a time not after the previous one
  std::uint64_t gaps = 0;                  ///< intervals longer than max_gap_s, not integrated
  std::uint64_t renormalizations = 0;      ///< times |q| was renormalised
  std::uint64_t rejected_implausible = 0;  ///< refused for a rate beyond max_rate_rad_s
  std::uint64_t state_restorations = 0;    ///< times the last good state had to be restored
};

struct TrackerState {
  /// The mode in use: TrackerParams::mode, with automatic resolved at the first sample.
  TrackingMode mode = TrackingMode::automatic;
  bool started = false;   ///< a first valid sample has set the time origin
  bool resuming = false;  ///< the next valid sample starts a new time origin (Tracker::resume)
  /// The gyro bias subtracted now, rad/s in the raw sensor axes: bias_seed_rad_s plus what the
  /// drift correction learned (its bias_offset_rad_s, through the gyro matrix's inverse).
  Eigen::Vector3d gyro_bias_rad_s = Eigen::Vector3d::Zero();
  /// Where the learning started, rad/s: TrackerParams::gyro_bias_rad_s, or the last
  /// Tracker::set_gyro_bias().
  Eigen::Vector3d bias_seed_rad_s = Eigen::Vector3d::Zero();
  GyroIntegratorState integrator;  ///< the orientation and the coning term's memory
  /// The drift correction's filters: inclination, heading and its scale state, rest detection
  /// and bias learning, the magnetic reference.
  DriftCorrectionState correction;
  GyroSaturationState saturation;  ///< the last reading, and the largest of each axis
  Estimate estimate;  ///< the latest (its time is the previous sample's, for the next interval)
  TrackerCounters counters;
};

}  // namespace imutrack
