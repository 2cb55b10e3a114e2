# Turning recorded samples into a calibration: rest-window means, static intervals, the gyro bias
# fitted with Ceres, the multi-position and magnetometer fits, Allan deviation, and the
# calibration file (written through logs' OutputFile).
imutrack_library(calibration
  src/allan_deviation.cpp
  src/allan_report.cpp
  src/calibration_file.cpp
  src/static_intervals.cpp
  src/gyro_bias_fit.cpp
  src/accel_pose_fit.cpp
  src/gyro_pose_fit.cpp
  src/multi_position_calibration.cpp
  src/mag_fit.cpp
  src/rest_check.cpp)
target_link_libraries(imutrack_calibration PUBLIC imutrack::tracker imutrack::logs
                      PRIVATE Ceres::ceres nlohmann_json::nlohmann_json)
