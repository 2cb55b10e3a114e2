// The file `imutrack run --state-file PATH` keeps between two runs: what the tracker learned about
// its sensor (LearnedSensor: the gyro bias and its uncertainty, the gyro's noise and scale error),
// with what it was learned on (the device, its protocol, the gyro calibration), so that a file
// saved for another device or calibration is not applied. JSON:
//
//   {"imutrack_state": 1, "saved": "2026-12-23T22:40:00Z", "device": "/dev/ttyUSB0",
//    "protocol": "xsens", "samples": 120000,
//    "calibration": {"gyro_bias_rad_s": [..3], "gyro_matrix": [[..3], [..3], [..3]]},
//    "learned": {"gyro_bias_rad_s": [..3], "bias_sigma_rad_s": .., "gyro_noise_rad_s": ..,
//                "gyro_scale_error": .., "gyro_scale_sigma": ..}}
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "imutrack/daemon/daemon_config.hpp"
#include "imutrack/tracker/learned_sensor.hpp"

namespace imutrack::daemon {

struct SavedState {
  static constexpr int kFormatVersion = 1;  ///< "imutrack_state"
  std::string saved_utc;                    ///< when it was written, ISO 8601
  std::string device;                       ///< DaemonConfig::device it was learned on
  std::string protocol;                     ///< ... and its protocol
  std::uint64_t samples = 0;                ///< how many samples it was learned from
  /// The gyro calibration in use (TrackerParams' gyro_bias_rad_s, raw units, and gyro_matrix):
  /// the learned bias is relative to it.
  Eigen::Vector3d calibration_bias_rad_s = Eigen::Vector3d::Zero();
  Eigen::Matrix3d gyro_matrix = Eigen::Matrix3d::Identity();
  LearnedSensor learned;
};

/// What a daemon with `config`, whose tracker has `state`, would save now.
SavedState state_to_save(const DaemonConfig& config, const TrackerState& state);

/// Reads a state file. Throws IoError naming the file and the field that is missing or not what
/// is expected.
SavedState read_state_file(const std::string& path);

/// Writes it atomically: to a temporary file beside the path, renamed over it once complete.
/// Throws IoError naming the path.
void write_state_file(const std::string& path, const SavedState& state);

/// Why a daemon with `config` must not start from `saved` (another device, protocol or gyro
/// calibration; what why_not_start_from() finds); empty if it may.
std::string why_not_for(const SavedState& saved, const DaemonConfig& config);

}  // namespace imutrack::daemon
