#include "imutrack/daemon/protocol_client.hpp"

#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <thread>

#include "imutrack/daemon/estimate_message.hpp"
#include "imutrack/daemon/listen_address.hpp"
#include "imutrack/logs/io_error.hpp"

namespace imutrack::daemon {

namespace {

using Clock = std::chrono::steady_clock;

// One attempt: a connected descriptor, or -1 with errno set.
int connect_once(const ListenAddress& where, int receive_buffer_bytes) {
  const auto open = [&](int family) {
    const int fd = ::socket(family, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd >= 0 && receive_buffer_bytes > 0) {
      ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &receive_buffer_bytes, sizeof receive_buffer_bytes);
    }
    return fd;
  };
  if (where.kind == ListenAddress::Kind::unix_socket) {
    sockaddr_un sa{};
    sa.sun_family = AF_UNIX;
    if (where.path.size() >= sizeof sa.sun_path) {
      errno = ENAMETOOLONG;
      return -1;
    }
    std::memcpy(sa.sun_path, where.path.c_str(), where.path.size() + 1);
    const int fd = open(AF_UNIX);
    if (fd >= 0 && ::connect(fd, reinterpret_cast<sockaddr*>(&sa), sizeof sa) == 0) return fd;
    const int error = errno;
    if (fd >= 0) ::close(fd);
    errno = error;
    return -1;
  }
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_NUMERICSERV;
  addrinfo* found = nullptr;
  if (::getaddrinfo(where.host.c_str(), where.port.c_str(), &hints, &found) != 0) {
    errno = EHOSTUNREACH;
    return -1;
  }
  int connected = -1, error = ECONNREFUSED;
  for (const addrinfo* a = found; a && connected < 0; a = a->ai_next) {
    const int fd = open(a->ai_family);
    if (fd < 0) continue;
    if (::connect(fd, a->ai_addr, a->ai_addrlen) == 0) {
      connected = fd;
    } else {
      error = errno;
      ::close(fd);
    }
  }
  ::freeaddrinfo(found);
  errno = error;
  return connected;
}

}  // namespace

ProtocolClient::ProtocolClient(const std::string& address, int receive_buffer_bytes,
                               double connect_timeout_s) {
  ListenAddress where;
  try {
    where = parse_listen_address(address);
  } catch (const std::invalid_argument& e) {
    throw IoError(std::string("cannot connect to ") + e.what());
  }
  const auto deadline = Clock::now() + std::chrono::duration<double>(connect_timeout_s);
  for (;;) {
    fd_ = connect_once(where, receive_buffer_bytes);
    if (fd_ >= 0) return;
    if (Clock::now() > deadline) {
      throw IoError(address + ": cannot connect to the daemon: " + std::strerror(errno));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

ProtocolClient::~ProtocolClient() {
  if (fd_ >= 0) ::close(fd_);
}

void ProtocolClient::send(std::string_view text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::send(fd_, text.data() + done, text.size() - done, MSG_NOSIGNAL);
    if (n <= 0) throw IoError(std::string("sending to the daemon: ") + std::strerror(errno));
    done += static_cast<std::size_t>(n);
  }
}

std::string ProtocolClient::line(double timeout_s) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    if (const auto nl = pending_.find('\n'); nl != std::string::npos) {
      std::string l = pending_.substr(0, nl);
      pending_.erase(0, nl + 1);
      return l;
    }
    const auto left = std::chrono::duration<double>(deadline - Clock::now());
    if (left.count() <= 0) return {};
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left.count() * 1000) + 1) <= 0) return {};
    char buf[8192];
    const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
    if (n <= 0) return {};
    pending_.append(buf, static_cast<std::size_t>(n));
  }
}

std::optional<nlohmann::json> ProtocolClient::wait_for(std::string_view klass, double timeout_s) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    const double left = std::chrono::duration<double>(deadline - Clock::now()).count();
    if (left <= 0) return std::nullopt;
    const std::string l = line(left);
    if (l.empty()) continue;
    nlohmann::json j = nlohmann::json::parse(l, nullptr, /*allow_exceptions=*/false);
    if (message_class(j) == klass) return j;
  }
}

}  // namespace imutrack::daemon
