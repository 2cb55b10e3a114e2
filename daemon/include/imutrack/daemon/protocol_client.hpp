// A client of the daemon's line protocol (json_protocol.hpp), as `imutrack demo`, the tests and
// the benchmarks use it: connect to an address in the form `--listen` takes, send requests, read
// reply lines with a timeout. Blocking, one connection, no threads.
#pragma once

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <string_view>

namespace imutrack::daemon {

class ProtocolClient {
 public:
  /// Connects to "HOST:PORT", "[IPV6]:PORT" or "unix:PATH" (listen_address.hpp), retrying for
  /// up to connect_timeout_s while the daemon starts. receive_buffer_bytes > 0 sets SO_RCVBUF (a
  /// small one makes a slow reader). Throws IoError naming the address.
  explicit ProtocolClient(const std::string& address, int receive_buffer_bytes = 0,
                          double connect_timeout_s = 2.0);
  ~ProtocolClient();
  ProtocolClient(const ProtocolClient&) = delete;
  ProtocolClient& operator=(const ProtocolClient&) = delete;

  /// Sends text as it is (a request such as "?POLL;\n"). Throws IoError if the daemon is gone.
  void send(std::string_view text);
  /// The next line without its newline; empty after timeout_s without one, or at the end.
  std::string line(double timeout_s = 2.0);
  /// The next line that is a JSON object whose "class" is klass (others are skipped), or
  /// nullopt after timeout_s.
  std::optional<nlohmann::json> wait_for(std::string_view klass, double timeout_s = 2.0);

 private:
  int fd_ = -1;
  std::string pending_;
};

}  // namespace imutrack::daemon
