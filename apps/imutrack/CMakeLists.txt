# The imutrack command: main.cpp and one file per subcommand (an arguments struct, its CLI11
# options, a function that runs it through the libraries). Tests run the executable as users do.
add_executable(imutrack
  main.cpp
  cli_values.cpp
  config_values.cpp
  tracking_options.cpp
  share_data.cpp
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
  calibrate_mag_command.cpp)
# The demo plays a bundled recording: installed under share/imutrack, else from the source tree.
target_compile_definitions(imutrack PRIVATE IMUTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(imutrack PRIVATE
  imutrack::tracker imutrack::logs imutrack::drivers imutrack::calibration imutrack::replay
  imutrack::daemon CLI11::CLI11 spdlog::spdlog PkgConfig::tomlplusplus imutrack_warnings)
