#include "imutrack/daemon/json_protocol.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>

#include "imutrack/logs/csv_numbers.hpp"
#include "imutrack/tracker/euler_angles.hpp"
#include "imutrack/version.hpp"

namespace imutrack::daemon {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r'))
    s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

// Writes into a buffer that formats cannot overrun: each number is bounded (below), and the
// line's fields are fixed, so kMaxLineBytes always suffices.
struct LineWriter {
  char* p;

  void text(std::string_view s) {
    std::memcpy(p, s.data(), s.size());
    p += s.size();
  }
  // A JSON number, or null where it is not finite (JSON has no NaN). Fixed-point with this many
  // decimals by the CSV writers' printer: fmt's fixed-precision path cost 1.2 µs a line against
  // 0.2 µs (bench/json_protocol_bench), and beyond ±9e9 (a corrupt device clock) it falls back to
  // the shortest exact form, "1e+300", which is JSON too. At most 32 characters a number.
  void number(double x, int decimals) {
    if (std::isfinite(x)) {
      p = append_fixed(p, x, decimals);
    } else {
      text("null");
    }
  }
  // Integers as integers, whatever their size: written as a double, a seq of 9000000000 would
  // read 9e+09.
  void integer(std::uint64_t v) { p = std::to_chars(p, p + 20, v).ptr; }
  void array3(const Eigen::Vector3d& v, int decimals) {
    text("[");
    for (int i = 0; i < 3; ++i) {
      if (i) text(",");
      number(v[i], decimals);
    }
    text("]");
  }
};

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
        if (!j["rate"].is_number() || !std::isfinite(j["rate"].get<double>()) ||
            !(j["rate"].get<double>() >= 0)) {
          error = "?WATCH: \"rate\" must be a finite number of Hz, 0 or more";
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
  LineWriter w{out};
  w.text("{\"class\":\"");
  w.text(klass);
  w.text("\",\"time\":");
  w.number(e.t_s, 6);
  w.text(",\"q\":[");
  const double q[4] = {e.q.w(), e.q.x(), e.q.y(), e.q.z()};
  for (int i = 0; i < 4; ++i) {
    if (i) w.text(",");
    w.number(q[i], 9);
  }
  w.text("],\"roll\":");
  w.number(rpy.roll_rad * kDeg, 4);
  w.text(",\"pitch\":");
  w.number(rpy.pitch_rad * kDeg, 4);
  w.text(",\"yaw\":");
  w.number(rpy.yaw_rad * kDeg, 4);
  w.text(",\"omega\":");
  w.array3(e.omega_rad_s, 6);
  w.text(",\"bias\":");
  w.array3(e.bias_rad_s, 7);
  // What the 6D/9D correction sees (0 in gyro mode), as x-io Fusion reports its internal states.
  w.text(",\"bias_sigma\":");
  w.number(e.bias_sigma_rad_s, 7);
  w.text(",\"inclination_error\":");
  w.number(e.inclination_error_deg, 4);
  w.text(",\"heading_error\":");
  w.number(e.heading_error_deg, 4);
  w.text(",\"scale_error\":");
  w.number(e.gyro_scale_error, 6);
  w.text(",\"status\":");
  w.integer(e.status);
  w.text(",\"seq\":");
  w.integer(e.sequence);
  w.text("}\n");
  return static_cast<std::size_t>(w.p - out);
}

std::string to_line(const Reply& reply) {
  // Requests and device paths are bytes from outside, not always UTF-8: invalid sequences become
  // U+FFFD (the serialiser would otherwise throw, and one request line stopped the daemon).
  return reply.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
}

std::string format_error(std::string_view message) {
  return to_line({{"class", "ERROR"}, {"message", std::string(message)}});
}

std::string format_version() {
  return to_line({{"class", "VERSION"},
                  {"release", kVersion},
                  {"proto_major", kProtocolMajor},
                  {"proto_minor", kProtocolMinor}});
}

}  // namespace imutrack::daemon
