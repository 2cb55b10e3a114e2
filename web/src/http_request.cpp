#include "imutrack/web/http_request.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>

#include <cctype>
#include <string>

namespace imutrack::web {

namespace {

bool equal_ignoring_case(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i]))) {
      return false;
    }
  }
  return true;
}

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// A byte a head may hold: printable ASCII, a tab, or (in values) obs-text; never a control byte.
bool allowed(char c) {
  const auto u = static_cast<unsigned char>(c);
  return u == '\t' || (u >= 0x20 && u != 0x7f);
}

// The next line of the head, without its CR LF (or LF); `rest` moves past it.
std::string_view next_line(std::string_view& rest) {
  const std::size_t nl = rest.find('\n');
  std::string_view line = rest.substr(0, nl);
  rest.remove_prefix(nl == std::string_view::npos ? rest.size() : nl + 1);
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  return line;
}

bool parse_request_line(std::string_view line, RequestHead& head) {
  const std::size_t a = line.find(' ');
  const std::size_t b = a == std::string_view::npos ? a : line.find(' ', a + 1);
  if (b == std::string_view::npos || line.find(' ', b + 1) != std::string_view::npos) return false;
  head.method = line.substr(0, a);
  head.target = line.substr(a + 1, b - a - 1);
  const std::string_view version = line.substr(b + 1);
  if (head.method.empty() || head.target.empty() || head.target.front() != '/') return false;
  for (const char c : head.method) {
    if (!std::isupper(static_cast<unsigned char>(c))) return false;
  }
  return version == "HTTP/1.1" || version == "HTTP/1.0";
}

}  // namespace

std::optional<std::size_t> request_head_end(std::string_view bytes) {
  for (std::size_t i = bytes.find('\n'); i != std::string_view::npos; i = bytes.find('\n', i + 1)) {
    if (i + 1 < bytes.size() && bytes[i + 1] == '\n') return i + 2;
    if (i + 2 < bytes.size() && bytes[i + 1] == '\r' && bytes[i + 2] == '\n') return i + 3;
  }
  return std::nullopt;
}

std::optional<RequestHead> parse_request_head(std::string_view bytes) {
  for (const char c : bytes) {
    if (!allowed(c) && c != '\r' && c != '\n') return std::nullopt;
  }
  RequestHead head;
  std::string_view rest = bytes;
  if (!parse_request_line(next_line(rest), head)) return std::nullopt;
  bool host_seen = false;
  for (std::string_view line = next_line(rest); !line.empty(); line = next_line(rest)) {
    const std::size_t colon = line.find(':');
    if (colon == 0 || colon == std::string_view::npos) return std::nullopt;
    const std::string_view name = line.substr(0, colon);
    if (name.find_first_of(" \t") != std::string_view::npos) return std::nullopt;
    const std::string_view value = trimmed(line.substr(colon + 1));
    if (equal_ignoring_case(name, "host")) {
      if (host_seen) return std::nullopt;
      host_seen = true;
      head.host = value;
    } else if (equal_ignoring_case(name, "content-length")) {
      head.has_body = head.has_body || value.find_first_not_of('0') != std::string_view::npos;
    } else if (equal_ignoring_case(name, "transfer-encoding")) {
      head.has_body = true;
    }
  }
  return head;
}

bool host_names_this_server(std::string_view host, int port) {
  std::string_view name = host, port_text;
  if (!host.empty() && host.front() == '[') {
    const std::size_t close = host.find(']');
    if (close == std::string_view::npos) return false;
    name = host.substr(1, close - 1);
    const std::string_view after = host.substr(close + 1);
    if (!after.empty() && after.front() != ':') return false;
    port_text = after.empty() ? after : after.substr(1);
    in6_addr v6{};
    if (name.size() >= INET6_ADDRSTRLEN) return false;
    const std::string literal(name);
    if (::inet_pton(AF_INET6, literal.c_str(), &v6) != 1) return false;
  } else {
    const std::size_t colon = host.rfind(':');
    name = host.substr(0, colon);
    port_text = colon == std::string_view::npos ? std::string_view() : host.substr(colon + 1);
    in_addr v4{};
    const std::string literal(name);
    if (!equal_ignoring_case(name, "localhost") &&
        (name.size() >= INET_ADDRSTRLEN || ::inet_pton(AF_INET, literal.c_str(), &v4) != 1)) {
      return false;
    }
  }
  if (port_text.empty()) return port == 80;
  return port_text == std::to_string(port);
}

std::string_view request_path(std::string_view target) {
  return target.substr(0, target.find('?'));
}

}  // namespace imutrack::web
