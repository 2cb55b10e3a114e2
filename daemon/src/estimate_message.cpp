#include "imutrack/daemon/estimate_message.hpp"

namespace imutrack::daemon {

namespace {

double element(const nlohmann::json& j, const char* key, std::size_t i) {
  const auto it = j.find(key);
  return it != j.end() && it->is_array() && i < it->size() && (*it)[i].is_number()
             ? (*it)[i].get<double>()
             : NAN;
}

Eigen::Vector3d triple(const nlohmann::json& j, const char* key) {
  return {element(j, key, 0), element(j, key, 1), element(j, key, 2)};
}

}  // namespace

double number_field(const nlohmann::json& message, const char* key) {
  if (!message.is_object()) return NAN;
  const auto it = message.find(key);
  return it != message.end() && it->is_number() ? it->get<double>() : NAN;
}

std::string message_class(const nlohmann::json& message) {
  if (!message.is_object()) return {};
  const auto it = message.find("class");
  return it != message.end() && it->is_string() ? it->get<std::string>() : std::string();
}

std::uint64_t count_field(const nlohmann::json& message, const char* key) {
  if (!message.is_object()) return 0;
  const auto it = message.find(key);
  return it != message.end() && it->is_number_unsigned() ? it->get<std::uint64_t>() : 0;
}

std::optional<EstimateMessage> read_estimate_message(const nlohmann::json& message) {
  const std::string klass = message_class(message);
  if (klass != "ATT" && klass != "POLL") return std::nullopt;
  EstimateMessage m;
  m.time_s = number_field(message, "time");
  m.q = Eigen::Quaterniond(element(message, "q", 0), element(message, "q", 1),
                           element(message, "q", 2), element(message, "q", 3));
  m.roll_deg = number_field(message, "roll");
  m.pitch_deg = number_field(message, "pitch");
  m.yaw_deg = number_field(message, "yaw");
  m.omega_rad_s = triple(message, "omega");
  m.bias_rad_s = triple(message, "bias");
  m.bias_sigma_rad_s = number_field(message, "bias_sigma");
  m.inclination_error_deg = number_field(message, "inclination_error");
  m.heading_error_deg = number_field(message, "heading_error");
  m.scale_error = number_field(message, "scale_error");
  m.status = static_cast<std::uint32_t>(count_field(message, "status"));
  m.seq = count_field(message, "seq");
  return m;
}

}  // namespace imutrack::daemon
