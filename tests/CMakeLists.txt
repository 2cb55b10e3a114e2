find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary per library, its tests labelled: `unit` (the library's own, in memory, and a
# few runs of the executable), `e2e` (daemons, sockets and the command line end to end).
# ctest -L unit runs the first kind alone. Each test has at most imutrack_test_timeout_s seconds
# (the slowest takes about 15 under the sanitizers): one that hangs fails by name instead of
# holding the run.
set(imutrack_test_timeout_s 300)
function(imutrack_test_binary name label)
  add_executable(${name}_tests ${ARGN})
  target_link_libraries(${name}_tests PRIVATE imutrack_test_support GTest::gtest_main)
  add_dependencies(${name}_tests imutrack)
  gtest_discover_tests(${name}_tests DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS ${label} TIMEOUT ${imutrack_test_timeout_s})
endfunction()

imutrack_test_binary(tracker unit
  s3_test.cpp
  gyro_integrator_test.cpp
  tracker_test.cpp
  tracker_state_test.cpp
  drift_correction_test.cpp
  rest_detector_test.cpp
  bias_learner_test.cpp
  inclination_correction_test.cpp
  magnetic_reference_test.cpp
  heading_estimator_test.cpp
  heading_filter_test.cpp
  gyro_saturation_test.cpp
  sample_and_hold_test.cpp
  field_along_path_test.cpp
  offline_lag_test.cpp
  correction_block_test.cpp
  estimate_resampler_test.cpp)
target_link_libraries(tracker_tests PRIVATE imutrack::replay)

imutrack_test_binary(bags unit
  mcap_conformance_test.cpp
  mcap_writer_test.cpp
  mcap_reader_chunks_test.cpp
  topic_clock_test.cpp
  log_index_test.cpp
  imu_messages_test.cpp)
target_link_libraries(bags_tests PRIVATE imutrack::bags nlohmann_json::nlohmann_json ZLIB::ZLIB)

imutrack_test_binary(logs unit
  sample_log_test.cpp
  regular_clock_fit_test.cpp
  column_layout_test.cpp
  output_file_test.cpp
  option_error_test.cpp)
target_link_libraries(logs_tests PRIVATE imutrack::replay ZLIB::ZLIB)

imutrack_test_binary(drivers unit
  xsens_decoder_test.cpp
  mip_decoder_test.cpp
  vectornav_decoder_test.cpp
  witmotion_decoder_test.cpp
  ascii_decoder_test.cpp
  protocol_round_trip_test.cpp
  sample_clock_test.cpp
  clockless_timing_test.cpp
  device_timeline_test.cpp)

imutrack_test_binary(replay unit
  replay_test.cpp
  log_time_replay_test.cpp
  replay_plot_test.cpp
  prefetching_sample_source_test.cpp
  temporary_file_spool_test.cpp
  broad_trials_test.cpp)
target_link_libraries(replay_tests PRIVATE imutrack::replay)

imutrack_test_binary(calibration unit
  allan_deviation_test.cpp
  rest_check_test.cpp
  $<$<BOOL:${IMUTRACK_CALIBRATION}>:calibration_test.cpp>
  $<$<BOOL:${IMUTRACK_CALIBRATION}>:multi_position_calibration_test.cpp>
  $<$<BOOL:${IMUTRACK_CALIBRATION}>:mag_fit_test.cpp>)
target_link_libraries(calibration_tests PRIVATE imutrack::calibration imutrack::replay)

# The daemon's parts: the device connection (on a pty), the reconnection schedule, the rate meter,
# ?BIAS.
imutrack_test_binary(daemon_parts unit
  device_connection_test.cpp
  reconnect_schedule_test.cpp
  rate_meter_test.cpp
  bias_request_test.cpp)

imutrack_test_binary(daemon e2e
  daemon_test.cpp
  daemon_limits_test.cpp
  client_connection_test.cpp
  json_protocol_test.cpp
  stream_health_test.cpp
  $<$<BOOL:${IMUTRACK_SYSTEMD}>:service_manager_test.cpp>
  state_file_test.cpp
  probe_cli_test.cpp)

imutrack_test_binary(cli e2e
  replay_cli_test.cpp
  replay_batch_cli_test.cpp
  replay_formats_cli_test.cpp
  foreign_csv_cli_test.cpp
  raw_capture_test.cpp
  output_safety_test.cpp
  progress_cli_test.cpp
  watch_cli_test.cpp
  tum_handoff_test.cpp
  robotics_logs_cli_test.cpp
  mcap_recording_test.cpp
  parameter_table_test.cpp
  $<$<BOOL:${IMUTRACK_CALIBRATION}>:calibration_handoff_test.cpp>)
target_link_libraries(cli_tests PRIVATE imutrack::replay imutrack::calibration ZLIB::ZLIB)

if(IMUTRACK_WEB)
  imutrack_test_binary(web e2e web_view_test.cpp web_view_hardening_test.cpp)
  target_link_libraries(web_tests PRIVATE imutrack::web PkgConfig::cpp_httplib)
endif()
if(IMUTRACK_MQTT)
  imutrack_test_binary(mqtt e2e mqtt_publisher_test.cpp)
  target_link_libraries(mqtt_tests PRIVATE imutrack::mqtt)
endif()

# End-to-end tests through pseudo-terminals, with the test-only shim that lets libserialport open
# ptys preloaded. The shim is plain C and built without sanitizers: it is loaded before everything.
enable_language(C)
add_library(libserialport_pty_shim MODULE support/libserialport_pty_shim.c)
target_compile_options(libserialport_pty_shim PRIVATE -fno-sanitize=all)
target_link_options(libserialport_pty_shim PRIVATE -fno-sanitize=all)
target_link_libraries(libserialport_pty_shim PRIVATE dl)

add_executable(imutrack_serial_tests serial_pty_test.cpp)
target_link_libraries(imutrack_serial_tests PRIVATE imutrack_test_support GTest::gtest_main
                                                    ZLIB::ZLIB)
add_dependencies(imutrack_serial_tests libserialport_pty_shim)
# Under AddressSanitizer its runtime must be the first library loaded: preload it before the shim.
set(serial_tests_preload "$<TARGET_FILE:libserialport_pty_shim>")
if(IMUTRACK_SANITIZE MATCHES "address")
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                  OUTPUT_VARIABLE asan_runtime OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(serial_tests_preload "${asan_runtime}:${serial_tests_preload}")
endif()
gtest_discover_tests(imutrack_serial_tests DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "LD_PRELOAD=${serial_tests_preload}" LABELS e2e
             TIMEOUT ${imutrack_test_timeout_s})

# The tracker built from another project with nothing but Eigen (the standalone project's own
# configure finds Eigen, and nothing else of imutrack's top level exists there), then run.
add_test(NAME StandaloneTracker.BuildsWithEigenAlone
  COMMAND ${CMAKE_COMMAND} -E env --unset=CXXFLAGS --unset=LDFLAGS
          sh -c "${CMAKE_COMMAND} -S ${CMAKE_CURRENT_SOURCE_DIR}/standalone_tracker -B standalone_tracker -G Ninja -DCMAKE_BUILD_TYPE=Release -DIMUTRACK_TRACKER_DIR=${PROJECT_SOURCE_DIR}/tracker -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER} >/dev/null && ${CMAKE_COMMAND} --build standalone_tracker && standalone_tracker/spin")
set_tests_properties(StandaloneTracker.BuildsWithEigenAlone PROPERTIES LABELS package)

# The package as another project finds it: the build installed into a scratch prefix, then
# examples/ configured against it with find_package(imutrack), built, and run. (Not in a sanitizer
# build: the examples are built without the sanitizers its libraries need.)
if(NOT IMUTRACK_SANITIZE)
add_test(NAME InstalledPackage.ExamplesBuildAndRunAgainstIt
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/installed_package_test.sh ${PROJECT_BINARY_DIR}
          ${PROJECT_SOURCE_DIR} ${CMAKE_CXX_COMPILER})
set_tests_properties(InstalledPackage.ExamplesBuildAndRunAgainstIt PROPERTIES RUN_SERIAL TRUE
                     LABELS package)
# The Debian packages (cmake/package.cmake) built with cpack, unpacked and run; lintian on them.
# Needs the man pages, so help2man (scripts/setup installs it), and the features the packages hold.
if(TARGET imutrack_man_pages AND IMUTRACK_PYTHON AND IMUTRACK_WEB AND IMUTRACK_MQTT)
add_test(NAME DebianPackage.BuildsUnpacksAndRunsTheDemo
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/debian_package_test.sh ${PROJECT_BINARY_DIR})
set_tests_properties(DebianPackage.BuildsUnpacksAndRunsTheDemo PROPERTIES RUN_SERIAL TRUE
                     LABELS package)
endif()
endif()

# The web view in headless Chromium (python3-selenium): the page against the daemon's stream,
# and through a restart of the daemon. Writes the screenshot docs/images/web_view.png came from.
if(NOT IMUTRACK_SANITIZE AND IMUTRACK_WEB)
add_test(NAME WebView.BrowserFollowsTheStreamAndARestart
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/web/browser_view_test.py
          $<TARGET_FILE:imutrack> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/web_view)
set_tests_properties(WebView.BrowserFollowsTheStreamAndARestart PROPERTIES LABELS browser)
endif()

# The docs are tests: each ```console transcript in README.md and docs/*.md run against this build,
# its printed lines compared with the page's (tests/docs/run_doc_examples.py; docs/development.md).
# Not in a sanitizer build: the pages show the release build's output, and its speed; and only in
# a build with every feature the pages show.
if(NOT IMUTRACK_SANITIZE AND IMUTRACK_CALIBRATION AND IMUTRACK_WEB AND IMUTRACK_MQTT)
  file(GLOB doc_pages CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/*.md)
  foreach(page ${PROJECT_SOURCE_DIR}/README.md ${doc_pages})
    file(RELATIVE_PATH page_name ${PROJECT_SOURCE_DIR} ${page})
    string(REPLACE "/" "." page_name ${page_name})
    add_test(NAME Docs.${page_name}
      COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/run_doc_examples.py
              --build ${PROJECT_BINARY_DIR} --source ${PROJECT_SOURCE_DIR} ${page})
    set_tests_properties(Docs.${page_name} PROPERTIES LABELS docs)
  endforeach()
endif()

# The bash completion, read from the commands' --help: subcommands, options, option values (the
# cases name calibrate's subcommands).
if(IMUTRACK_CALIBRATION)
add_test(NAME BashCompletion.CompletesFromTheHelp
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bash_completion_test.sh
          ${PROJECT_SOURCE_DIR}/apps/imutrack/imutrack.bash-completion $<TARGET_FILE:imutrack>)
set_tests_properties(BashCompletion.CompletesFromTheHelp PROPERTIES LABELS e2e)
endif()
