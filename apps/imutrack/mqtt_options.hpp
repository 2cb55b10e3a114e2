// `--mqtt URL`, `--topic`, `--mqtt-rate`, `--mqtt-qos` and `--mqtt-keepalive` of `run`: the MQTT
// publisher (mqtt/mqtt_publisher.hpp).
#pragma once

#include <CLI/CLI.hpp>
#include <memory>

#include "imutrack/mqtt/mqtt_publisher.hpp"

namespace imutrack::cli {

struct MqttOptions {
  mqtt::MqttConfig config;
};

void add_mqtt_options(CLI::App& cmd, MqttOptions& options);

/// The publisher the options ask for (nullptr: no --mqtt). Throws IoError for a bad URL or topic.
std::unique_ptr<mqtt::MqttPublisher> start_mqtt_publisher(MqttOptions& options);

}  // namespace imutrack::cli
