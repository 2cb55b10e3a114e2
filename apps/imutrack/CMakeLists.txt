# The imutrack command: main.cpp and one file per subcommand (an arguments struct, its CLI11
# options, a function that runs it through the libraries). Tests run the executable as users do.
add_executable(imutrack
  main.cpp
  cli_values.cpp
  config_values.cpp
  tracking_options.cpp
  params_command.cpp
  share_data.cpp
  replay_command.cpp
  replay_batch_command.cpp
  decode_command.cpp
  emulate_command.cpp
  ports_command.cpp
  topics_command.cpp
  probe_command.cpp
  terminal_progress.cpp
  capture_command.cpp
  run_command.cpp
  demo_command.cpp
  allan_command.cpp
  watch_command.cpp
  started_sink.cpp
  $<IF:$<BOOL:${IMUTRACK_WEB}>,web_options.cpp,web_options_absent.cpp>
  $<IF:$<BOOL:${IMUTRACK_MQTT}>,mqtt_options.cpp,mqtt_options_absent.cpp>)
# The calibration fits' commands, with IMUTRACK_CALIBRATION (the calibration file and allan need
# no Ceres and are always there).
if(IMUTRACK_CALIBRATION)
  target_sources(imutrack PRIVATE calibrate_command.cpp calibrate_multipos_command.cpp
                                  calibrate_mag_command.cpp)
endif()
# The demo plays a bundled recording: installed under share/imutrack, else from the source tree.
target_compile_definitions(imutrack PRIVATE IMUTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                            IMUTRACK_THREE_JS="${IMUTRACK_THREE_JS}")
target_link_libraries(imutrack PRIVATE
  imutrack::tracker imutrack::logs imutrack::bags imutrack::drivers imutrack::calibration
  imutrack::replay
  imutrack::daemon CLI11::CLI11 spdlog::spdlog PkgConfig::tomlplusplus imutrack_features
  imutrack_warnings)
if(IMUTRACK_WEB)
  target_link_libraries(imutrack PRIVATE imutrack::web)
endif()
if(IMUTRACK_MQTT)
  target_link_libraries(imutrack PRIVATE imutrack::mqtt)
endif()

# Man pages from the commands' --help (help2man), built with the executable when help2man is
# there: build/man/imutrack.1.gz, imutrack-replay.1.gz, ... (cmake/man_pages.cmake).
find_program(IMUTRACK_HELP2MAN help2man)
find_program(IMUTRACK_GZIP gzip)
# (Not in sanitizer or fuzzing builds, which are not installed.)
if(IMUTRACK_HELP2MAN AND IMUTRACK_GZIP AND NOT CMAKE_CROSSCOMPILING AND NOT IMUTRACK_SANITIZE
   AND NOT IMUTRACK_FUZZ)
  set(man_dir ${PROJECT_BINARY_DIR}/man)
  add_custom_command(
    OUTPUT ${man_dir}/imutrack.1.gz
    COMMAND ${CMAKE_COMMAND} -DIMUTRACK=$<TARGET_FILE:imutrack> -DHELP2MAN=${IMUTRACK_HELP2MAN}
            -DGZIP=${IMUTRACK_GZIP} -DVERSION=${PROJECT_VERSION} -DOUT=${man_dir}
            -P ${PROJECT_SOURCE_DIR}/cmake/man_pages.cmake
    DEPENDS imutrack ${PROJECT_SOURCE_DIR}/cmake/man_pages.cmake
    COMMENT "Writing the man pages with help2man"
    VERBATIM)
  add_custom_target(imutrack_man_pages ALL DEPENDS ${man_dir}/imutrack.1.gz)
  install(DIRECTORY ${man_dir}/ DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT runtime
          FILES_MATCHING PATTERN "*.1.gz")
else()
  message(STATUS "imutrack: no help2man, the man pages are not built")
endif()
