# What the tests and the benchmarks share: synthetic motions, byte deliveries, a daemon on an
# emulated IMU, orientation CSVs read back, running the executable, scratch folders (and, with IMUTRACK_MQTT, a broker).
add_library(imutrack_test_support STATIC
  synthetic_motion.cpp
  orientation_rows.cpp
  serial_delivery.cpp
  clockless_stream.cpp
  daemon_rig.cpp
  decoder_harness.cpp
  run_command.cpp
  temp_dir.cpp
  $<$<BOOL:${IMUTRACK_MQTT}>:mosquitto_broker.cpp>)
target_include_directories(imutrack_test_support PUBLIC ${PROJECT_SOURCE_DIR}/tests)
# spdlog as the libraries link it (the shared library): a test that reads their log sees the one
# registry they write to.
target_link_libraries(imutrack_test_support PUBLIC imutrack::daemon imutrack::drivers spdlog::spdlog
                      imutrack_features imutrack_warnings PRIVATE util)
if(IMUTRACK_MQTT)
  target_link_libraries(imutrack_test_support PUBLIC PkgConfig::libmosquitto)
endif()
target_compile_definitions(imutrack_test_support PUBLIC
  IMUTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  IMUTRACK_BINARY="$<TARGET_FILE:imutrack>"
  IMUTRACK_THREE_JS="${IMUTRACK_THREE_JS}")
