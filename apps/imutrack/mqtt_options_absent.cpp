// `--mqtt` in an imutrack built without MQTT (IMUTRACK_MQTT=OFF): the flags are there, so that a
// config file or a script written for a full build gets a clear refusal, not "unknown".
#include "mqtt_options.hpp"

namespace imutrack::cli {

void add_mqtt_options(CLI::App& cmd, MqttOptions& o) {
  const char* help = "Not built: publishing to MQTT (IMUTRACK_MQTT=OFF)";
  cmd.add_option("--mqtt", o.url, help);
  cmd.add_option("--topic", o.topic_prefix, help);
  cmd.add_option("--mqtt-rate", o.rate_hz, help);
  cmd.add_option("--mqtt-qos", o.qos, help);
  cmd.add_option("--mqtt-keepalive", o.keepalive_s, help);
}

StartedSink start_mqtt_publisher(MqttOptions& o) {
  if (o.url.empty()) return {};
  refuse_feature_not_built("--mqtt", "publishing to MQTT", "IMUTRACK_MQTT");
}

}  // namespace imutrack::cli
