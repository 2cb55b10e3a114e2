# The core: S³ math, the gyro integrator and the tracker. Depends on Eigen only, and builds on its
# own from another project (add_subdirectory(path/to/imutrack/tracker)): tests/standalone_tracker
# checks that.
if(NOT TARGET Eigen3::Eigen)
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)
endif()
add_library(imutrack_tracker
  src/gravity_alignment.cpp
  src/tracker.cpp
  src/drift_correction.cpp
  src/vector_lowpass.cpp
  src/forward_backward_smoother.cpp
  src/estimate_resampler.cpp
  src/rest_bias.cpp)
add_library(imutrack::tracker ALIAS imutrack_tracker)
target_include_directories(imutrack_tracker PUBLIC include)
target_compile_features(imutrack_tracker PUBLIC cxx_std_20)
target_link_libraries(imutrack_tracker PUBLIC Eigen3::Eigen)
if(TARGET imutrack_warnings)
  target_link_libraries(imutrack_tracker PRIVATE imutrack_warnings)
endif()
