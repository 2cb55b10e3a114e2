#include "mqtt_options.hpp"

#include <unistd.h>

#include "imutrack/logs/io_error.hpp"
#include "imutrack/logs/option_error.hpp"
#include "number_validators.hpp"

namespace imutrack::cli {

namespace {

// imutrack/HOSTNAME: daemons on several machines publish apart without being told.
std::string default_topic_prefix() {
  char host[256] = {};
  if (::gethostname(host, sizeof host - 1) != 0 || host[0] == '\0') return "imutrack";
  return std::string("imutrack/") + host;
}

}  // namespace

void add_mqtt_options(CLI::App& cmd, MqttOptions& o) {
  o.config.url.clear();
  cmd.add_option("--mqtt", o.config.url,
                 "Publish the estimates, device and health to this MQTT broker: "
                 "mqtt://HOST[:PORT] (port 1883 by default)");
  cmd.add_option("--topic", o.config.topic_prefix,
                 "Topic prefix of the MQTT messages: PREFIX/attitude, /device, /health, /status "
                 "(default imutrack/HOSTNAME)");
  cmd.add_option("--mqtt-rate", o.config.rate_hz,
                 "Most attitude messages a second to MQTT; 0: every estimate (default 10)")
      ->check(non_negative_number);
  cmd.add_option("--mqtt-qos", o.config.qos, "MQTT QoS of the attitude messages (default 0)")
      ->check(CLI::IsMember({0, 1, 2}));
  cmd.add_option("--mqtt-keepalive", o.config.keepalive_s,
                 "MQTT keep-alive, s: a daemon that vanished is declared offline by the broker "
                 "after 1.5 times this (default 10)")
      ->check(CLI::Range(5, 65535));  // libmosquitto refuses less than 5 s
  o.config.topic_prefix.clear();
}

std::unique_ptr<mqtt::MqttPublisher> start_mqtt_publisher(MqttOptions& o) {
  if (o.config.url.empty()) return nullptr;
  if (o.config.topic_prefix.empty()) o.config.topic_prefix = default_topic_prefix();
  try {
    return std::make_unique<mqtt::MqttPublisher>(o.config);
  } catch (const OptionError& e) {
    throw IoError(e.spelled([](std::string_view field) {
      return std::string(field == "url"            ? "--mqtt"
                         : field == "topic_prefix" ? "--topic"
                         : field == "qos"          ? "--mqtt-qos"
                         : field == "keepalive_s"  ? "--mqtt-keepalive"
                                                   : field);
    }));
  }
}

}  // namespace imutrack::cli
