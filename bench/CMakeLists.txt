find_package(benchmark REQUIRED)  # IMUTRACK_BENCHMARKS

add_executable(integrator_bench integrator_bench.cpp)
target_link_libraries(integrator_bench PRIVATE imutrack::tracker benchmark::benchmark imutrack_warnings)

add_executable(tracker_modes_bench tracker_modes_bench.cpp broad07_readings.cpp)
target_link_libraries(tracker_modes_bench PRIVATE imutrack::tracker imutrack::logs
                                                  benchmark::benchmark imutrack_warnings)
target_compile_definitions(tracker_modes_bench PRIVATE IMUTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The filters the tracker is measured against, built from their public source with the project's
# own flags when it is there (scripts/fetch-reference-filters clones it into .reference/); their
# rows join tracker_modes_bench's, in one process. Without it the benchmark has imutrack's rows only.
set(IMUTRACK_FUSION_SOURCE_DIR "${PROJECT_SOURCE_DIR}/.reference/Fusion" CACHE PATH
    "x-io Fusion's source (its repository's root), for tracker_modes_bench")
set(IMUTRACK_VQF_SOURCE_DIR "${PROJECT_SOURCE_DIR}/.reference/vqf" CACHE PATH
    "VQF's source (its repository's root), for tracker_modes_bench")
if(EXISTS "${IMUTRACK_FUSION_SOURCE_DIR}/Fusion/FusionAhrs.c")
  set(CMAKE_C_FLAGS_RELEASE "${CMAKE_CXX_FLAGS_RELEASE}")  # the project's -O2 (C's default is -O3)
  enable_language(C)
  file(GLOB fusion_sources "${IMUTRACK_FUSION_SOURCE_DIR}/Fusion/*.c")
  add_library(reference_fusion STATIC ${fusion_sources})
  target_include_directories(reference_fusion SYSTEM PUBLIC "${IMUTRACK_FUSION_SOURCE_DIR}/Fusion")
  target_link_libraries(reference_fusion PUBLIC m)
  target_sources(tracker_modes_bench PRIVATE fusion_rows.cpp)
  target_link_libraries(tracker_modes_bench PRIVATE reference_fusion)
  target_compile_definitions(tracker_modes_bench PRIVATE IMUTRACK_WITH_FUSION)
  message(STATUS "tracker_modes_bench: with x-io Fusion from ${IMUTRACK_FUSION_SOURCE_DIR}")
endif()
if(EXISTS "${IMUTRACK_VQF_SOURCE_DIR}/vqf/cpp/vqf.cpp")
  add_library(reference_vqf STATIC "${IMUTRACK_VQF_SOURCE_DIR}/vqf/cpp/vqf.cpp")
  target_include_directories(reference_vqf SYSTEM PUBLIC "${IMUTRACK_VQF_SOURCE_DIR}/vqf/cpp")
  target_sources(tracker_modes_bench PRIVATE vqf_rows.cpp)
  target_link_libraries(tracker_modes_bench PRIVATE reference_vqf)
  target_compile_definitions(tracker_modes_bench PRIVATE IMUTRACK_WITH_VQF)
  message(STATUS "tracker_modes_bench: with VQF from ${IMUTRACK_VQF_SOURCE_DIR}")
endif()

add_executable(replay_bench replay_bench.cpp)
target_link_libraries(replay_bench PRIVATE imutrack::replay ZLIB::ZLIB benchmark::benchmark
                                           imutrack_warnings)
target_compile_definitions(replay_bench PRIVATE IMUTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(decode_bench decode_bench.cpp)
target_link_libraries(decode_bench PRIVATE imutrack::drivers benchmark::benchmark imutrack_warnings)
target_compile_definitions(decode_bench PRIVATE IMUTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The daemon's latency, plain and with the web view and MQTT on (so only with both built).
if(IMUTRACK_WEB AND IMUTRACK_MQTT)
  add_executable(daemon_latency daemon_latency.cpp)
  target_link_libraries(daemon_latency PRIVATE imutrack_test_support imutrack::web imutrack::mqtt
                        PkgConfig::cpp_httplib spdlog::spdlog)
endif()

add_executable(json_protocol_bench json_protocol_bench.cpp)
target_link_libraries(json_protocol_bench PRIVATE imutrack::daemon benchmark::benchmark
                                                  imutrack_warnings)

if(IMUTRACK_CALIBRATION)
  add_executable(calibration_bench calibration_bench.cpp)
  target_link_libraries(calibration_bench PRIVATE imutrack::calibration benchmark::benchmark
                                                  imutrack_warnings)
  target_compile_definitions(calibration_bench PRIVATE IMUTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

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

add_executable(clockless_timing_bench clockless_timing_bench.cpp)
target_link_libraries(clockless_timing_bench PRIVATE imutrack_test_support benchmark::benchmark)

add_executable(log_reading_bench log_reading_bench.cpp)
target_link_libraries(log_reading_bench PRIVATE imutrack::bags imutrack_warnings)
