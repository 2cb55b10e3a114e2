#include "daemon/json_protocol.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>

#include "imutrack/drivers/csv_numbers.hpp"
#include "imutrack/tracker/euler_angles.hpp"

namespace imutrack::daemon {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r'))
    s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

// A JSON number, or null where it is not finite (JSON has no NaN).
char* number(char* p, double x, int decimals) {
  if (!std::isfinite(x)) {
    std::memcpy(p, "null", 4);
    return p + 4;
  }
  return append_fixed(p, x, decimals);
}

char* text(char* p, const char* s) {
  const std::size_t n = std::strlen(s);
  std::memcpy(p, s, n);
  return p + n;
}

char* array3(char* p, const Eigen::Vector3d& v, int decimals) {
  *p++ = '[';
  for (int i = 0; i < 3; ++i) {
    if (i) *p++ = ',';
    p = number(p, v[i], decimals);
  }
  *p++ = ']';
  return p;
}

}  // namespace

std::optional<Request> parse_request(std::string_view line, std::string& error) {
  line = trim(line);
  if (!line.empty() && line.back() == ';') line.remove_suffix(1);
  line = trim(line);
  if (line.empty() || line.front() != '?') {
    error = "expected a request such as ?WATCH={\"enable\":true}; ?POLL; ?DEVICE; ?TARE; ?BIAS;";
    return std::nullopt;
  }
  line.remove_prefix(1);
  const std::size_t eq = line.find('=');
  const std::string_view name = line.substr(0, eq);
  const std::string_view argument = eq == std::string_view::npos ? "" : line.substr(eq + 1);
  Request r;
  if (name == "WATCH") {
    r.kind = Request::watch;
    if (!argument.empty()) {
      const nlohmann::json j = nlohmann::json::parse(argument, nullptr, /*allow_exceptions=*/false);
      if (j.is_discarded() || !j.is_object()) {
        error = "?WATCH: expected a JSON object such as {\"enable\":true,\"rate\":10}";
        return std::nullopt;
      }
      if (j.contains("enable")) {
        if (!j["enable"].is_boolean()) {
          error = "?WATCH: \"enable\" must be true or false";
          return std::nullopt;
        }
        r.watch_enable = j["enable"].get<bool>();
      }
      if (j.contains("rate")) {
        if (!j["rate"].is_number() || !(j["rate"].get<double>() >= 0)) {
          error = "?WATCH: \"rate\" must be a number of Hz, 0 or more";
          return std::nullopt;
        }
        r.watch_rate_hz = j["rate"].get<double>();
      }
    }
    return r;
  }
  if (!argument.empty()) {
    error = "?" + std::string(name) + " takes no argument";
    return std::nullopt;
  }
  if (name == "POLL")
    r.kind = Request::poll;
  else if (name == "DEVICE")
    r.kind = Request::device;
  else if (name == "TARE")
    r.kind = Request::tare;
  else if (name == "BIAS")
    r.kind = Request::bias;
  else {
    error = "unknown request ?" + std::string(name.substr(0, 40)) +
            ": expected WATCH, POLL, DEVICE, TARE or BIAS";
    return std::nullopt;
  }
  return r;
}

std::size_t format_estimate(char* out, const char* klass, const Estimate& e) {
  constexpr double kDeg = 180.0 / std::numbers::pi;
  const EulerAngles<double> rpy = euler_angles_zyx(e.q);
  char* p = out;
  p = text(p, "{\"class\":\"");
  p = text(p, klass);
  p = text(p, "\",\"time\":");
  p = number(p, e.t_s, 6);
  p = text(p, ",\"q\":[");
  const double q[4] = {e.q.w(), e.q.x(), e.q.y(), e.q.z()};
  for (int i = 0; i < 4; ++i) {
    if (i) *p++ = ',';
    p = number(p, q[i], 9);
  }
  p = text(p, "],\"roll\":");
  p = number(p, rpy.roll_rad * kDeg, 4);
  p = text(p, ",\"pitch\":");
  p = number(p, rpy.pitch_rad * kDeg, 4);
  p = text(p, ",\"yaw\":");
  p = number(p, rpy.yaw_rad * kDeg, 4);
  p = text(p, ",\"omega\":");
  p = array3(p, e.omega_rad_s, 6);
  p = text(p, ",\"bias\":");
  p = array3(p, e.bias_rad_s, 7);
  // What the 6D/9D correction sees (0 in gyro mode), as x-io Fusion reports its internal states.
  p = text(p, ",\"bias_sigma\":");
  p = number(p, e.bias_sigma_rad_s, 7);
  p = text(p, ",\"inclination_error\":");
  p = number(p, e.inclination_error_deg, 4);
  p = text(p, ",\"heading_error\":");
  p = number(p, e.heading_error_deg, 4);
  p = text(p, ",\"status\":");
  p = append_fixed(p, static_cast<double>(e.status), 0);
  p = text(p, ",\"seq\":");
  p = append_fixed(p, static_cast<double>(e.sequence), 0);
  p = text(p, "}\n");
  return static_cast<std::size_t>(p - out);
}

std::string json_string(std::string_view s) {
  // Requests and device paths are bytes from outside, not always UTF-8: invalid sequences become
  // U+FFFD (the serialiser would otherwise throw, and one request line stopped the daemon).
  return nlohmann::json(std::string(s))
      .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string format_error(std::string_view message) {
  return "{\"class\":\"ERROR\",\"message\":" + json_string(message) + "}\n";
}

std::string format_version() {
  return "{\"class\":\"VERSION\",\"release\":\"0.1.0\",\"proto_major\":" +
         std::to_string(kProtocolMajor) + ",\"proto_minor\":" + std::to_string(kProtocolMinor) +
         "}\n";
}

}  // namespace imutrack::daemon
