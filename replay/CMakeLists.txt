# The offline pipeline: read a sample log (or decode a capture), track, smooth, resample at query
# times, and score against ground truth the BROAD way.
add_library(imutrack_replay
  src/orientation_error.cpp
  src/replay.cpp)
add_library(imutrack::replay ALIAS imutrack_replay)
target_include_directories(imutrack_replay PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(imutrack_replay PROPERTIES EXPORT_NAME replay)
imutrack_set_warnings(imutrack_replay)
target_link_libraries(imutrack_replay PUBLIC imutrack::tracker imutrack::logs imutrack::drivers)
