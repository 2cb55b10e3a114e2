// One client of the stream server. Its output is a ring of bytes that grows as needed up to a
// bound: when a client does not read, the oldest whole lines are dropped (and counted) to make
// room, each drop costing the length of the line, not of the buffer, so a slow client can never
// stall the loop or the other clients, and what it does read is always whole lines. A client
// whose socket takes nothing for long (stalled_for) is for the server to close. Its input buffer is
// bounded too: a line longer than that is refused with an ERROR.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace imutrack::daemon {

class ClientConnection {
 public:
  static constexpr std::size_t kOutputBytes = 256 * 1024;  ///< the bound of the output buffer
  static constexpr std::size_t kInputBytes = 4096;

  explicit ClientConnection(int fd);
  ~ClientConnection();
  ClientConnection(const ClientConnection&) = delete;
  ClientConnection& operator=(const ClientConnection&) = delete;

  int fd() const { return fd_; }
  /// Queues a whole line (ending in '\n'), dropping the oldest unsent lines if it does not fit.
  void enqueue(std::string_view line);
  bool has_output() const { return size_ > 0 || !rest_of_line_.empty(); }
  /// Writes what the socket takes now; false if the client is gone. When the socket took less
  /// than all, the client is blocked until the socket is writable again (unblock()).
  bool flush();
  bool blocked() const { return blocked_; }
  void unblock() { blocked_ = false; }
  /// How long output has waited without the socket taking a byte, s (0 with none waiting), at
  /// now_s on the steady clock.
  double stalled_for(double now_s) const { return has_output() ? now_s - progress_s_ : 0.0; }
  /// Reads what arrived; calls on_line for each complete line. false if the client closed.
  template <typename OnLine>
  bool receive(OnLine&& on_line);

  std::uint64_t dropped_lines() const { return dropped_lines_; }

  // What this client asked to watch.
  bool watching = false;
  double watch_interval_s = 0.0;  ///< 0: every estimate
  double next_due_t_s = -1e300;   ///< sample time from which the next estimate is due
  /// It sent ?BIAS and waits for the answer: kept on the connection, so a client that leaves
  /// takes its wait with it and a later client on the same descriptor is not answered.
  bool waiting_for_bias = false;

  // The stream server's bookkeeping (stream_server.hpp).
  std::uint32_t ready_events = 0;  ///< epoll's events of this round
  bool polling_output = false;     ///< epoll is asked for EPOLLOUT (it is blocked)

 private:
  bool read_some(char* buffer, std::size_t size, std::size_t& got);
  /// The length of the unsent line that starts at the i-th unsent byte, its newline included.
  std::size_t line_length(std::size_t i) const;
  void copy_out(std::size_t n, char* to) const;  ///< the first n unsent bytes of the ring
  void consume(std::size_t n);                   ///< the first n unsent bytes are gone
  void grow(std::size_t needed);
  void drop_oldest_line();

  int fd_;
  std::vector<char> ring_;
  std::size_t head_ = 0, size_ = 0;  ///< the unsent bytes: size_ from ring_[head_] on, wrapping
  bool head_line_started_ = false;   ///< part of the ring's first line has been sent already
  std::string rest_of_line_;         ///< the unsent rest of a line being sent, before the ring
  bool blocked_ = false;
  double progress_s_ = 0.0;  ///< when output last started waiting or the socket last took some
  std::string input_;
  bool discarding_long_line_ = false;
  std::uint64_t dropped_lines_ = 0;
};

template <typename OnLine>
bool ClientConnection::receive(OnLine&& on_line) {
  char buffer[1024];
  std::size_t got = 0;
  if (!read_some(buffer, sizeof buffer, got)) return false;
  for (std::size_t i = 0; i < got; ++i) {
    const char c = buffer[i];
    if (c == '\n') {
      if (discarding_long_line_) {
        discarding_long_line_ = false;
      } else {
        on_line(std::string_view(input_));
      }
      input_.clear();
    } else if (!discarding_long_line_) {
      if (input_.size() == kInputBytes) {
        discarding_long_line_ = true;
        input_.clear();
        enqueue("{\"class\":\"ERROR\",\"message\":\"request longer than 4096 bytes, ignored\"}\n");
      } else {
        input_.push_back(c);
      }
    }
  }
  return true;
}

}  // namespace imutrack::daemon
