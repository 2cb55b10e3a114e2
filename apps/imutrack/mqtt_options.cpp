#include "mqtt_options.hpp"

#include <unistd.h>

#include "imutrack/logs/io_error.hpp"
#include "imutrack/logs/option_error.hpp"
#include "imutrack/mqtt/mqtt_publisher.hpp"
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
  const mqtt::MqttConfig defaults;
  o = {"", "", defaults.rate_hz, defaults.qos, defaults.keepalive_s};
  cmd.add_option("--mqtt", o.url,
                 "Publish the estimates, device and health to this MQTT broker: "
                 "mqtt://HOST[:PORT] (port 1883 by default)");
  cmd.add_option("--topic", o.topic_prefix,
                 "Topic prefix of the MQTT messages: PREFIX/attitude, /device, /health, /status "
                 "(default imutrack/HOSTNAME)");
  cmd.add_option("--mqtt-rate", o.rate_hz,
                 "Most attitude messages a second to MQTT; 0: every estimate (default 10)")
      ->check(non_negative_number);
  cmd.add_option("--mqtt-qos", o.qos, "MQTT QoS of the attitude messages (default 0)")
      ->check(CLI::IsMember({0, 1, 2}));
  cmd.add_option("--mqtt-keepalive", o.keepalive_s,
                 "MQTT keep-alive, s: a daemon that vanished is declared offline by the broker "
                 "after 1.5 times this (default 10)")
      ->check(CLI::Range(5, 65535));  // libmosquitto refuses less than 5 s
}

StartedSink start_mqtt_publisher(MqttOptions& o) {
  if (o.url.empty()) return {};
  mqtt::MqttConfig config;
  config.url = o.url;
  config.topic_prefix = o.topic_prefix.empty() ? default_topic_prefix() : o.topic_prefix;
  config.rate_hz = o.rate_hz;
  config.qos = o.qos;
  config.keepalive_s = o.keepalive_s;
  try {
    return {std::make_unique<mqtt::MqttPublisher>(config),
            config.url + " under " + config.topic_prefix + "/"};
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
