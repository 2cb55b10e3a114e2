// `--mqtt URL`, `--topic`, `--mqtt-rate`, `--mqtt-qos` and `--mqtt-keepalive` of `run`: the MQTT
// publisher (mqtt/mqtt_publisher.hpp), when built (IMUTRACK_MQTT).
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "started_sink.hpp"

namespace imutrack::cli {

/// What the flags say; their defaults are the publisher's (mqtt::MqttConfig).
struct MqttOptions {
  std::string url;           ///< empty: no --mqtt
  std::string topic_prefix;  ///< empty: imutrack/HOSTNAME
  double rate_hz = 0;
  int qos = 0;
  int keepalive_s = 0;
};

void add_mqtt_options(CLI::App& cmd, MqttOptions& options);

/// The publisher the options ask for (none without --mqtt); where = "URL under PREFIX/". Throws
/// IoError for a bad URL or topic.
StartedSink start_mqtt_publisher(MqttOptions& options);

}  // namespace imutrack::cli
