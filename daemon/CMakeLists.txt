# The daemon: one poll() loop from the serial device through the tracker to the clients of its
# JSON line protocol, with recordings, stream health warnings, and the client class of the protocol.
add_library(imutrack_daemon
  src/json_protocol.cpp
  src/client_connection.cpp
  src/listen_address.cpp
  src/stream_server.cpp
  src/recorder.cpp
  src/stream_health.cpp
  src/protocol_client.cpp
  src/service_manager.cpp
  src/daemon.cpp)
add_library(imutrack::daemon ALIAS imutrack_daemon)
target_include_directories(imutrack_daemon PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(imutrack_daemon PROPERTIES EXPORT_NAME daemon)
imutrack_set_warnings(imutrack_daemon)
target_link_libraries(imutrack_daemon PUBLIC imutrack::tracker imutrack::logs imutrack::drivers
                      nlohmann_json::nlohmann_json
                      PRIVATE spdlog::spdlog PkgConfig::libsystemd)
