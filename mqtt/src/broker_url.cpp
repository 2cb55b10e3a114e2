#include "imutrack/mqtt/broker_url.hpp"

#include <charconv>
#include <stdexcept>

namespace imutrack::mqtt {

BrokerUrl parse_broker_url(std::string_view text) {
  std::string_view rest = text;
  if (rest.starts_with("mqtts://")) {
    throw std::invalid_argument("mqtts:// (TLS) is not supported; use mqtt://HOST[:PORT]");
  }
  if (rest.starts_with("mqtt://")) rest.remove_prefix(7);
  if (const auto scheme = rest.find("://"); scheme != std::string_view::npos) {
    throw std::invalid_argument("unknown scheme \"" + std::string(rest.substr(0, scheme)) +
                                "\" (expected mqtt://HOST[:PORT])");
  }
  if (!rest.empty() && rest.back() == '/') rest.remove_suffix(1);
  BrokerUrl url;
  std::string_view port;
  if (rest.starts_with("[")) {
    const auto close = rest.find(']');
    if (close == std::string_view::npos) {
      throw std::invalid_argument("no ']' after the IPv6 address");
    }
    url.host = std::string(rest.substr(1, close - 1));
    const std::string_view after = rest.substr(close + 1);
    if (!after.empty() && !after.starts_with(":")) {
      throw std::invalid_argument("expected :PORT after ']'");
    }
    if (!after.empty()) port = after.substr(1);
  } else {
    const auto colon = rest.find(':');
    url.host = std::string(rest.substr(0, colon));
    if (colon != std::string_view::npos) port = rest.substr(colon + 1);
  }
  if (url.host.empty()) {
    throw std::invalid_argument("no host (expected mqtt://HOST[:PORT])");
  }
  if (!port.empty() || rest.find(':') != std::string_view::npos) {
    int value = 0;
    const auto [end, error] = std::from_chars(port.data(), port.data() + port.size(), value);
    if (port.empty() || error != std::errc() || end != port.data() + port.size() || value < 1 ||
        value > 65535) {
      throw std::invalid_argument("port \"" + std::string(port) +
                                  "\" is not a number from 1 to 65535");
    }
    url.port = value;
  }
  return url;
}

}  // namespace imutrack::mqtt
