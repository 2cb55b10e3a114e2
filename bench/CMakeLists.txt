find_package(benchmark REQUIRED)

add_executable(integrator_bench integrator_bench.cpp)
target_link_libraries(integrator_bench PRIVATE imutrack::tracker benchmark::benchmark imutrack_warnings)

add_executable(tracker_modes_bench tracker_modes_bench.cpp)
target_link_libraries(tracker_modes_bench PRIVATE imutrack::tracker imutrack::drivers
                                                  benchmark::benchmark imutrack_warnings)
target_compile_definitions(tracker_modes_bench PRIVATE IMUTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(replay_bench replay_bench.cpp)
target_link_libraries(replay_bench PRIVATE imutrack::replay ZLIB::ZLIB benchmark::benchmark
                                           imutrack_warnings)
target_compile_definitions(replay_bench PRIVATE IMUTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(decode_bench decode_bench.cpp)
target_link_libraries(decode_bench PRIVATE imutrack::drivers benchmark::benchmark imutrack_warnings)
target_compile_definitions(decode_bench PRIVATE IMUTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(daemon_latency daemon_latency.cpp ../tests/support/mosquitto_broker.cpp
               ../tests/support/temp_dir.cpp)
target_include_directories(daemon_latency PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(daemon_latency PRIVATE imutrack::daemon imutrack::web imutrack::mqtt
                      PkgConfig::cpp_httplib spdlog::spdlog imutrack_warnings)
target_compile_definitions(daemon_latency PRIVATE IMUTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                  IMUTRACK_THREE_JS="${IMUTRACK_THREE_JS}")

add_executable(json_protocol_bench json_protocol_bench.cpp)
target_link_libraries(json_protocol_bench PRIVATE imutrack::daemon benchmark::benchmark
                                                  imutrack_warnings)

add_executable(calibration_bench calibration_bench.cpp)
target_link_libraries(calibration_bench PRIVATE imutrack::calibration benchmark::benchmark
                                                imutrack_warnings)
target_compile_definitions(calibration_bench PRIVATE IMUTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(allan_bench allan_bench.cpp)
target_link_libraries(allan_bench PRIVATE imutrack::calibration benchmark::benchmark imutrack_warnings)

add_executable(long_log long_log.cpp)
target_link_libraries(long_log PRIVATE imutrack::logs imutrack_warnings)

if(IMUTRACK_BUILD_TESTS)
  # Not a measurement: checks that every benchmark still runs (a few iterations each).
  add_test(NAME bench_smoke_integrator
           COMMAND integrator_bench --benchmark_min_time=0.001)
  add_test(NAME bench_smoke_replay
           COMMAND replay_bench --benchmark_min_time=0.001)
  add_test(NAME bench_smoke_decode
           COMMAND decode_bench --benchmark_min_time=0.001)
  add_test(NAME bench_smoke_json_protocol
           COMMAND json_protocol_bench --benchmark_min_time=0.001)
  add_test(NAME bench_smoke_tracker_modes
           COMMAND tracker_modes_bench --benchmark_min_time=0.001)
endif()

add_executable(clockless_timing_bench clockless_timing_bench.cpp ../tests/support/serial_delivery.cpp
               ../tests/support/synthetic_motion.cpp)
target_include_directories(clockless_timing_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(clockless_timing_bench PRIVATE imutrack::drivers benchmark::benchmark
                                                     imutrack_warnings)
