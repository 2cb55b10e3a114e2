// libFuzzer target for the daemon's whole request path: any bytes arrive on a client's socket,
// are split into lines by the connection, answered by the daemon and sent back. Every reply must
// be one line of valid JSON, and the daemon must answer a well-formed request afterwards: no
// input may throw, stop it or corrupt what it sends.
#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>
#include <string_view>

#include "imutrack/daemon/daemon.hpp"

namespace {

imutrack::daemon::Daemon& the_daemon() {
  static const std::unique_ptr<imutrack::daemon::Daemon> daemon = [] {
    spdlog::set_level(spdlog::level::off);
    imutrack::daemon::DaemonConfig config;
    config.device = "/dev/imutrack-absent";  // never opened: run() is not called
    config.protocol = "mip";
    config.listen = "127.0.0.1:0";
    return std::make_unique<imutrack::daemon::Daemon>(config);
  }();
  return *daemon;
}

// Everything the client side can read now.
std::string drain(int fd) {
  std::string out;
  char buffer[4096];
  for (ssize_t n; (n = ::recv(fd, buffer, sizeof buffer, MSG_DONTWAIT)) > 0;) {
    out.append(buffer, static_cast<std::size_t>(n));
  }
  return out;
}

void expect_json_lines(std::string_view replies) {
  if (!replies.empty() && replies.back() != '\n') std::abort();
  for (std::size_t begin = 0; begin < replies.size();) {
    const std::size_t end = replies.find('\n', begin);
    if (!nlohmann::json::accept(replies.substr(begin, end - begin))) std::abort();
    begin = end + 1;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  imutrack::daemon::Daemon& daemon = the_daemon();
  int sv[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0) std::abort();
  const int client_side = sv[1];
  {
    imutrack::daemon::ClientConnection connection(sv[0]);  // closes sv[0]
    const auto answer = [&](std::string_view line) { daemon.handle_request(connection, line); };
    for (std::size_t sent = 0; sent < size;) {
      const ssize_t n = ::send(client_side, data + sent, size - sent, MSG_NOSIGNAL);
      if (n <= 0) std::abort();
      sent += static_cast<std::size_t>(n);
      for (std::size_t k = 0; k <= size / 1024 + 1; ++k) {
        if (!connection.receive(answer)) std::abort();
      }
      if (!connection.flush()) std::abort();
      expect_json_lines(drain(client_side));
    }
    // Still answering: a complete request after whatever came before.
    const std::string poll = "\n?DEVICE;\n";
    if (::send(client_side, poll.data(), poll.size(), MSG_NOSIGNAL) !=
        static_cast<ssize_t>(poll.size())) {
      std::abort();
    }
    if (!connection.receive(answer) || !connection.flush()) std::abort();
    const std::string replies = drain(client_side);
    expect_json_lines(replies);
    if (replies.find("\"class\":\"DEVICE\"") == std::string::npos) std::abort();
  }
  ::close(client_side);
  return 0;
}
