#include "imutrack/daemon/listen_address.hpp"

#include <stdexcept>

namespace imutrack::daemon {

namespace {

constexpr std::string_view kForms = "expected HOST:PORT, [IPV6]:PORT or unix:PATH";

[[noreturn]] void refuse(std::string_view text, const std::string& why) {
  throw std::invalid_argument("\"" + std::string(text.substr(0, 80)) + "\": " + why);
}

}  // namespace

ListenAddress parse_listen_address(std::string_view text) {
  ListenAddress a;
  if (text.rfind("unix:", 0) == 0) {
    a.kind = ListenAddress::Kind::unix_socket;
    a.path = std::string(text.substr(5));
    if (a.path.empty()) refuse(text, "no socket path after unix:");
    return a;
  }
  const std::size_t colon = text.rfind(':');
  if (colon == std::string_view::npos) refuse(text, "no port (" + std::string(kForms) + ")");
  std::string_view host = text.substr(0, colon);
  const std::string_view port = text.substr(colon + 1);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') {
    host = host.substr(1, host.size() - 2);
  } else if (host.find(':') != std::string_view::npos) {
    refuse(text, "an IPv6 address goes in brackets, as [::1]:2948");
  }
  if (host.empty()) {
    refuse(text, "no host (127.0.0.1 for this machine only, 0.0.0.0 for every interface)");
  }
  const bool digits = !port.empty() && port.size() <= 5 &&
                      port.find_first_not_of("0123456789") == std::string_view::npos;
  if (!digits || std::stoul(std::string(port)) > 65535) {
    refuse(text,
           "port \"" + std::string(port.substr(0, 20)) + "\" is not a number from 0 to 65535");
  }
  a.host = std::string(host);
  a.port = std::string(port);
  return a;
}

}  // namespace imutrack::daemon
