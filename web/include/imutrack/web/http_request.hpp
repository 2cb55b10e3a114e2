// The head of an HTTP/1.x request, as the web view takes it: strictly. The view serves a few
// fixed files and one event stream, so it needs no more than the method, the target and the Host
// header, and it refuses what a page never sends rather than guessing (RFC 9112 §2.2 lets a
// server reject what it does not parse). No decoding of the target is done: a target is matched
// as it came, so "%00", ".." and encoded separators never name a file.
#pragma once

#include <cstddef>
#include <optional>
#include <string_view>

namespace imutrack::web {

/// The most bytes a head may have (request line and headers): a page's requests are far smaller.
inline constexpr std::size_t kMaxRequestHead = 8192;

struct RequestHead {
  std::string_view method;  ///< "GET", "HEAD", ...
  std::string_view target;  ///< as sent, query included ("/events?x")
  std::string_view host;    ///< the Host header's value; empty if there was none
  bool has_body = false;    ///< a Content-Length above 0, or a Transfer-Encoding
};

/// Where the head in `bytes` ends (one past its blank line, CRLF CRLF or LF LF); nullopt while
/// it has not ended.
std::optional<std::size_t> request_head_end(std::string_view bytes);

/// The head (up to its end, as request_head_end found it), or nullopt for one that is not a
/// well-formed HTTP/1.0 or 1.1 request: a bad request line, a header without a colon, a control
/// byte, two Host headers.
std::optional<RequestHead> parse_request_head(std::string_view head);

/// The target's path: up to its query.
std::string_view request_path(std::string_view target);

/// Whether a Host header names this server listening on `port`: "localhost", an IPv4 address
/// or a bracketed IPv6 address, with that port (or none when it is 80). A name that a DNS
/// server answers is refused: a page on another site could make it name this machine (DNS
/// rebinding) and read the stream.
bool host_names_this_server(std::string_view host, int port);

}  // namespace imutrack::web
