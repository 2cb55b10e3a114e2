// One client of the stream server. Its output buffer grows as needed up to a bound: when a client
// does not read, the oldest whole lines are dropped (and counted) to make room, so a slow client
// can never stall the loop or the other clients, and what it does read is always whole lines. Its
// input buffer is bounded too: a line longer than that is refused with an ERROR.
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
  bool has_output() const { return head_ < tail_; }
  /// Writes what the socket takes now; false if the client is gone.
  bool flush();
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

 private:
  bool read_some(char* buffer, std::size_t size, std::size_t& got);

  int fd_;
  std::vector<char> output_;
  std::size_t head_ = 0, tail_ = 0;  ///< unsent bytes are output_[head_, tail_)
  bool head_line_started_ = false;   ///< part of the first unsent line has been sent already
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
