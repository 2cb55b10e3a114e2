# The examples, built as another project would build them: against an installed imutrack.
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=/usr/local && cmake --build build-examples
# With only the tracker installed (-DIMUTRACK_TRACKER_ONLY=ON), only track_gyro is built.
cmake_minimum_required(VERSION 3.25)
project(imutrack_examples LANGUAGES CXX)

find_package(imutrack 0.2 REQUIRED COMPONENTS tracker OPTIONAL_COMPONENTS replay daemon)

add_executable(track_gyro track_gyro.cpp)
target_link_libraries(track_gyro PRIVATE imutrack::tracker)

if(imutrack_replay_FOUND)
  add_executable(replay_log replay_log.cpp)
  target_link_libraries(replay_log PRIVATE imutrack::replay)
endif()
if(imutrack_daemon_FOUND)
  add_executable(watch_daemon watch_daemon.cpp)
  target_link_libraries(watch_daemon PRIVATE imutrack::daemon)
endif()
