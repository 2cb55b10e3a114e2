// A test client of the daemon: connects over TCP (HOST:PORT) or a Unix socket (unix:PATH), sends
// lines, reads lines with a timeout.
#pragma once

#include <string>

namespace imutrack::testing {

class LineClient {
 public:
  /// Connects, retrying for up to 2 s while the server starts. Throws std::runtime_error.
  explicit LineClient(const std::string& address, int receive_buffer_bytes = 0);
  ~LineClient();
  LineClient(const LineClient&) = delete;
  LineClient& operator=(const LineClient&) = delete;

  void send(const std::string& text);
  /// The next line without its newline; empty after timeout_s without one.
  std::string line(double timeout_s = 2.0);

 private:
  int fd_ = -1;
  std::string pending_;
};

}  // namespace imutrack::testing
