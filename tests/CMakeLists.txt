find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(imutrack_tests
  support/synthetic_motion.cpp
  s3_test.cpp
  gyro_integrator_test.cpp
  tracker_test.cpp
  sample_log_test.cpp
  replay_test.cpp
  replay_cli_test.cpp
  xsens_decoder_test.cpp
  mip_decoder_test.cpp
  vectornav_decoder_test.cpp
  witmotion_decoder_test.cpp
  ascii_decoder_test.cpp
  protocol_round_trip_test.cpp
  support/decoder_harness.cpp
  support/run_command.cpp
  support/temp_dir.cpp)
target_include_directories(imutrack_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(imutrack_tests PRIVATE imutrack_commands GTest::gtest_main ZLIB::ZLIB imutrack_warnings)
target_compile_definitions(imutrack_tests PRIVATE
  IMUTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  IMUTRACK_BINARY="$<TARGET_FILE:imutrack>")
gtest_discover_tests(imutrack_tests DISCOVERY_TIMEOUT 60)
