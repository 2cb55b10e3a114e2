// The calibration file (JSON, versioned), written by every `imutrack calibrate` command and read
// by `replay` and `run` with --calibration:
//   {"format": "imutrack-calibration", "version": 1,
//    "gyro":  {"bias": [bx, by, bz], "matrix": [[..],[..],[..]]},     rad/s; unitless
//    "accel": {"bias": [3], "matrix": [[3],[3],[3]]},                 m/s²; unitless
//    "mag":   {"bias": [3], "matrix": [[3],[3],[3]]},                 raw units; unitless
//    "noise": {"gyro_noise_density": N, ...},                          optional numbers
//    "source": {"input": "log.csv", "time": "2026-12-12T09:00:00Z", "method": "bias"}}
// The corrected reading is matrix · (raw − bias). For raw counts the matrix carries the scale;
// for the multi-position method it is T·K (Tedaldi et al.). A section a method did not fit is
// left out.
#pragma once

#include <Eigen/Core>
#include <map>
#include <optional>
#include <string>

namespace imutrack {

struct SensorCalibration {
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();        ///< raw units
  Eigen::Matrix3d matrix = Eigen::Matrix3d::Identity();  ///< raw units → SI
};

struct Calibration {
  std::optional<SensorCalibration> gyro;
  std::optional<SensorCalibration> accel;
  std::optional<SensorCalibration> mag;  ///< hard iron (bias) and soft iron (symmetric matrix)
  std::map<std::string, double> noise;   ///< e.g. gyro_noise_density (rad/s/√Hz)
  std::string source_input, source_time, source_method;
};

inline constexpr const char* kCalibrationFormat = "imutrack-calibration";
inline constexpr int kCalibrationVersion = 1;

/// Writes the file (replacing it). Throws IoError.
void write_calibration_file(const std::string& path, const Calibration& calibration);
/// Reads and checks it (format, version, shapes, finite numbers). Throws IoError naming the file
/// and the field.
Calibration read_calibration_file(const std::string& path);

}  // namespace imutrack
