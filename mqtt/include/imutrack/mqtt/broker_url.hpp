// Where the broker is, as `--mqtt` spells it: "mqtt://HOST[:PORT]" or "HOST[:PORT]" (PORT 1883
// unless given; an IPv6 address in brackets). TLS ("mqtts://") is not supported: say so rather
// than connect in the clear.
#pragma once

#include <string>
#include <string_view>

namespace imutrack::mqtt {

struct BrokerUrl {
  std::string host;  ///< without the brackets of an IPv6 address
  int port = 1883;
};

/// Throws std::invalid_argument with a one-line reason for anything else.
BrokerUrl parse_broker_url(std::string_view text);

}  // namespace imutrack::mqtt
