# The daemon: one poll() loop from the serial device through the tracker to the clients of its
# JSON line protocol, with recordings, stream health warnings, and the client class of the protocol.
imutrack_library(daemon
  src/json_protocol.cpp
  src/estimate_message.cpp
  src/client_connection.cpp
  src/listen_address.cpp
  src/tcp_listener.cpp
  src/stream_server.cpp
  src/recorder.cpp
  src/stream_health.cpp
  src/protocol_client.cpp
  src/service_manager.cpp
  src/state_file.cpp
  src/daemon.cpp)
target_link_libraries(imutrack_daemon PUBLIC imutrack::tracker imutrack::logs imutrack::drivers
                      nlohmann_json::nlohmann_json
                      PRIVATE spdlog::spdlog PkgConfig::libsystemd)
