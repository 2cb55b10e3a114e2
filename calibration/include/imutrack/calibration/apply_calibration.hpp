// A calibration file's sections, handed to the tracker: ω = T (raw − b) for the gyro,
// a = T_a (raw − b_a) for the accelerometer and m = T_m (raw − b_m) for the magnetometer
// (tracker_params.hpp).
#pragma once

#include "imutrack/calibration/calibration_file.hpp"
#include "imutrack/tracker/tracker_params.hpp"

namespace imutrack {

/// Whether the file corrects any sensor (a file may hold only noise figures, from `allan`).
inline bool corrects_a_sensor(const Calibration& calibration) {
  return calibration.gyro || calibration.accel || calibration.mag;
}

/// Sets the tracker's gyro, accel and mag corrections from the sections the file has; the others
/// are left as they are.
inline void apply_calibration(const Calibration& calibration, TrackerParams& params) {
  if (calibration.gyro) {
    params.gyro_bias_rad_s = calibration.gyro->bias;
    params.gyro_matrix = calibration.gyro->matrix;
  }
  if (calibration.accel) {
    params.accel_bias = calibration.accel->bias;
    params.accel_matrix = calibration.accel->matrix;
  }
  if (calibration.mag) {
    params.mag_bias = calibration.mag->bias;
    params.mag_matrix = calibration.mag->matrix;
  }
}

}  // namespace imutrack
