# Turning recorded samples into a calibration: rest-window means, static intervals, the gyro bias
# fitted with Ceres, the multi-position and magnetometer fits, Allan deviation, and the
# calibration file (written through logs' OutputFile).
# Without IMUTRACK_CALIBRATION the library has what needs no Ceres: the calibration file (so a
# calibration made elsewhere still applies), rest checks, static intervals and Allan deviation.
set(calibration_sources
  src/allan_deviation.cpp
  src/allan_report.cpp
  src/calibration_file.cpp
  src/static_intervals.cpp
  src/rest_check.cpp)
if(IMUTRACK_CALIBRATION)
  list(APPEND calibration_sources
    src/gyro_bias_fit.cpp
    src/accel_pose_fit.cpp
    src/gyro_pose_fit.cpp
    src/multi_position_calibration.cpp
    src/mag_fit.cpp)
endif()
imutrack_library(calibration ${calibration_sources})
target_link_libraries(imutrack_calibration PUBLIC imutrack::tracker imutrack::logs
                      PRIVATE nlohmann_json::nlohmann_json)
if(IMUTRACK_CALIBRATION)
  target_link_libraries(imutrack_calibration PRIVATE Ceres::ceres)
endif()
