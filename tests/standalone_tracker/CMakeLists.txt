# Another project that uses imutrack's tracker alone: nothing of imutrack's top level, no library
# but Eigen. Built by the test StandaloneTracker.BuildsWithEigenAlone (tests/CMakeLists.txt).
cmake_minimum_required(VERSION 3.25)
project(standalone_tracker LANGUAGES CXX)
add_subdirectory(${IMUTRACK_TRACKER_DIR} imutrack_tracker)
add_executable(spin spin.cpp)
target_link_libraries(spin PRIVATE imutrack::tracker)
