# Turning recorded samples into a calibration: for now the mean gyro over a rest window;
# Ceres-based fits and Allan deviation arrive with their issue.
add_library(imutrack_calibration src/rest_bias.cpp src/allan_deviation.cpp)
add_library(imutrack::calibration ALIAS imutrack_calibration)
target_include_directories(imutrack_calibration PUBLIC include)
target_link_libraries(imutrack_calibration PUBLIC imutrack::tracker PRIVATE imutrack_warnings)
