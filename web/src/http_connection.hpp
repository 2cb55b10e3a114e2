// One connection of the web view: the request head being read, then the answer being sent, or
// the event stream (whose next events wait until the socket has taken the last ones: the page
// gets the newest estimate when it can, never a backlog). Non-blocking; the view's loop polls it.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace imutrack::web {

struct HttpConnection {
  enum class State { reading, answering, streaming };

  HttpConnection(int fd, std::string peer, double now_s);
  ~HttpConnection();
  HttpConnection(const HttpConnection&) = delete;
  HttpConnection& operator=(const HttpConnection&) = delete;

  /// Reads what arrived into `in`, until it holds `limit` bytes; false on an error. A peer that
  /// closed its side sets peer_closed.
  bool receive(std::size_t limit);
  /// Sends what the socket takes of `out`; false on an error. Each byte taken is progress.
  bool send_some(double now_s);
  bool has_output() const { return sent < out.size(); }
  /// Queues bytes to send (after what is waiting) at now_s: from then on the socket must take
  /// some within the view's write timeout.
  void queue(std::string_view bytes, double now_s);

  int fd;
  std::string peer;  ///< the peer's address, for the per-address limit
  double opened_s;
  double progress_s;  ///< when the socket last took a byte (or the connection opened)
  State state = State::reading;
  bool peer_closed = false;
  std::string in;
  std::string out;
  std::size_t sent = 0;
  // The event stream's: what it has sent.
  std::uint64_t seen_estimate = 0, seen_device = 0;
  double last_event_s = 0;
};

}  // namespace imutrack::web
