# The offline pipeline: read a sample log (or decode a capture), track, smooth, resample at query
# times, and score against ground truth the BROAD way.
imutrack_library(replay
  src/orientation_error.cpp
  src/replay.cpp)
target_link_libraries(imutrack_replay PUBLIC imutrack::tracker imutrack::logs imutrack::drivers)
