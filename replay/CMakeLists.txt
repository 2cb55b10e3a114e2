# The offline pipeline: read a sample log (or decode a capture), track, smooth, resample at query
# times, and score against ground truth the BROAD way; whole datasets on several threads.
imutrack_library(replay
  src/orientation_error.cpp
  src/replay.cpp
  src/replay_outputs.cpp
  src/replay_options_check.cpp
  src/batch.cpp
  src/replay_plot.cpp
  src/prefetching_sample_source.cpp
  src/temporary_file_spool.cpp
  src/write_behind_outputs.cpp
  src/usable_cpus.cpp)
find_package(Threads REQUIRED)
target_link_libraries(imutrack_replay PUBLIC imutrack::tracker imutrack::logs imutrack::bags
                      imutrack::drivers
                      PRIVATE Threads::Threads)
