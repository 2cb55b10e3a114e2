# The imutrack command: the subcommands live in a library so the tests can run them in-process.
add_library(imutrack_commands
  cli_values.cpp
  config_values.cpp
  output_paths.cpp
  tracking_options.cpp
  utc_time.cpp
  replay.cpp
  replay_command.cpp
  decode_command.cpp
  emulate_command.cpp
  ports_command.cpp
  probe_command.cpp
  capture_command.cpp
  run_command.cpp
  demo_command.cpp
  allan_command.cpp
  calibrate_command.cpp
  calibrate_multipos_command.cpp
  calibrate_mag_command.cpp
  daemon/json_protocol.cpp
  daemon/client_connection.cpp
  daemon/stream_server.cpp
  daemon/recorder.cpp
  daemon/stream_health.cpp
  daemon/daemon.cpp)
target_include_directories(imutrack_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# The demo plays a bundled recording from the source tree.
target_compile_definitions(imutrack_commands PRIVATE IMUTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(imutrack_commands
  PUBLIC imutrack::tracker imutrack::drivers imutrack::calibration CLI11::CLI11 spdlog::spdlog
         nlohmann_json::nlohmann_json PkgConfig::tomlplusplus
  PRIVATE imutrack_warnings)

add_executable(imutrack main.cpp)
target_link_libraries(imutrack PRIVATE imutrack_commands imutrack_warnings)
