# libFuzzer targets, built only in a clang build with -DIMUTRACK_FUZZ=ON (scripts/fuzz).
foreach(protocol xsens mip vectornav witmotion ascii)
  add_executable(fuzz_${protocol} decoder_fuzzer.cpp)
  target_compile_definitions(fuzz_${protocol} PRIVATE IMUTRACK_FUZZ_PROTOCOL="${protocol}")
  target_link_libraries(fuzz_${protocol} PRIVATE imutrack::drivers)
  target_link_options(fuzz_${protocol} PRIVATE -fsanitize=fuzzer)
endforeach()
# The MCAP and ROS 1 bag readers, their chunks and the Imu messages in them.
add_executable(fuzz_topic_log topic_log_fuzzer.cpp)
target_link_libraries(fuzz_topic_log PRIVATE imutrack::bags)
target_link_options(fuzz_topic_log PRIVATE -fsanitize=fuzzer)
add_executable(fuzz_sample_log sample_log_fuzzer.cpp)
target_link_libraries(fuzz_sample_log PRIVATE imutrack::logs)
target_link_options(fuzz_sample_log PRIVATE -fsanitize=fuzzer)
# The daemon's request parser and replies.
add_executable(fuzz_request request_fuzzer.cpp)
target_link_libraries(fuzz_request PRIVATE imutrack::daemon nlohmann_json::nlohmann_json)
target_link_options(fuzz_request PRIVATE -fsanitize=fuzzer)
# The whole request path of a daemon: connection, line splitting, request, reply.
add_executable(fuzz_daemon daemon_request_fuzzer.cpp)
target_link_libraries(fuzz_daemon PRIVATE imutrack::daemon)
target_link_options(fuzz_daemon PRIVATE -fsanitize=fuzzer)
# The web view's request heads and Host check.
if(IMUTRACK_WEB)
  add_executable(fuzz_web web_request_fuzzer.cpp)
  target_link_libraries(fuzz_web PRIVATE imutrack::web)
  target_link_options(fuzz_web PRIVATE -fsanitize=fuzzer)
endif()
