// Where the daemon listens, as `--listen` and the config file's `listen` spell it:
//   HOST:PORT     a host name ("localhost") or numeric address ("127.0.0.1"), resolved with
//                 getaddrinfo when the server starts; PORT is 0–65535 (0: the kernel picks one)
//   [IPV6]:PORT   a numeric IPv6 address in brackets ("[::1]:2948")
//   unix:PATH     a Unix stream socket
// Parsed before anything is opened, so a bad value is a usage error that names what was wrong
// (":abc" and ":70000" are refused, not taken for a random port or 70000 mod 65536).
#pragma once

#include <string>
#include <string_view>

namespace imutrack::daemon {

struct ListenAddress {
  enum class Kind { tcp, unix_socket };
  Kind kind = Kind::tcp;
  std::string host;  ///< tcp: the host as given, without the brackets of an IPv6 address
  std::string port;  ///< tcp: the port in decimal, 0–65535
  std::string path;  ///< unix_socket: the socket's path
};

/// Throws std::invalid_argument with a one-line reason ("port \"abc\" is not a number from 0 to
/// 65535") for anything that is not one of the forms above. A host is always required: listening
/// on every interface is asked for as 0.0.0.0 or [::], never implied by an empty host.
ListenAddress parse_listen_address(std::string_view text);

}  // namespace imutrack::daemon
