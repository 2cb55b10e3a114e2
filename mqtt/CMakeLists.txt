# The daemon's estimates on an MQTT broker (libmosquitto): a LiveSink with its own thread, a
# bounded queue, reconnects and a retained online/offline status.
pkg_check_modules(libmosquitto REQUIRED IMPORTED_TARGET GLOBAL libmosquitto)
imutrack_library(mqtt
  src/broker_url.cpp
  src/mqtt_publisher.cpp)
target_link_libraries(imutrack_mqtt PUBLIC imutrack::daemon PRIVATE imutrack::logs spdlog::spdlog
                      PkgConfig::libmosquitto)
