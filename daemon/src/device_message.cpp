#include "imutrack/daemon/device_message.hpp"

#include "imutrack/daemon/estimate_message.hpp"

namespace imutrack::daemon {

namespace {

const nlohmann::json& object_field(const nlohmann::json& j, const char* key) {
  static const nlohmann::json kNone = nlohmann::json::object();
  const auto it = j.find(key);
  return it != j.end() && it->is_object() ? *it : kNone;
}

std::string text_field(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_string() ? it->get<std::string>() : std::string();
}

bool flag_field(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_boolean() && it->get<bool>();
}

}  // namespace

std::optional<DeviceMessage> read_device_message(const nlohmann::json& message) {
  if (message_class(message) != "DEVICE") return std::nullopt;
  DeviceMessage m;
  m.path = text_field(message, "path");
  m.protocol = text_field(message, "protocol");
  m.backend = text_field(message, "backend");
  m.connected = flag_field(message, "connected");
  m.rate_hz = number_field(message, "rate_hz");
  m.samples = count_field(message, "samples");
  m.reconnects = count_field(message, "reconnects");
  m.out_of_order = count_field(message, "out_of_order");
  const nlohmann::json& decoder = object_field(message, "decoder");
  m.frames = count_field(decoder, "frames");
  m.checksum_errors = count_field(decoder, "checksum_errors");
  m.bytes_skipped = count_field(decoder, "bytes_skipped");
  m.unknown_messages = count_field(decoder, "unknown_messages");
  m.truncated_frames = count_field(decoder, "truncated_frames");
  m.mode = text_field(object_field(message, "tracker"), "mode");
  m.clients = count_field(message, "clients");
  m.refused_clients = count_field(message, "refused_clients");
  m.stalled_clients = count_field(message, "stalled_clients");
  m.dropped_lines = count_field(message, "dropped_lines");
  const nlohmann::json& recording = object_field(message, "recording");
  m.record = text_field(recording, "record");
  m.capture = text_field(recording, "capture");
  m.recorded_rows = count_field(recording, "rows");
  m.timing_from = text_field(object_field(message, "timing"), "from");
  m.error = text_field(message, "error");
  return m;
}

}  // namespace imutrack::daemon
