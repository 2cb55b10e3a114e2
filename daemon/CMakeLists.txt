# The daemon: one poll() loop from the serial device through the tracker to the clients of its
# JSON line protocol, with recordings, stream health warnings, and the client class of the protocol.
# Under systemd the daemon talks to it through libsystemd; without IMUTRACK_SYSTEMD it runs as it
# does outside systemd.
if(IMUTRACK_SYSTEMD)
  set(service_manager_source src/service_manager.cpp)
else()
  set(service_manager_source src/service_manager_absent.cpp)
endif()
imutrack_library(daemon
  src/json_protocol.cpp
  src/estimate_message.cpp
  src/device_message.cpp
  src/client_connection.cpp
  src/listen_address.cpp
  src/tcp_listener.cpp
  src/stream_server.cpp
  src/recorder.cpp
  src/stream_health.cpp
  src/protocol_client.cpp
  ${service_manager_source}
  src/state_file.cpp
  src/reconnect_schedule.cpp
  src/device_connection.cpp
  src/bias_request.cpp
  src/daemon.cpp)
target_link_libraries(imutrack_daemon PUBLIC imutrack::tracker imutrack::logs imutrack::bags
                      imutrack::drivers
                      nlohmann_json::nlohmann_json
                      PRIVATE spdlog::spdlog)
if(IMUTRACK_SYSTEMD)
  target_link_libraries(imutrack_daemon PRIVATE PkgConfig::libsystemd)
endif()
