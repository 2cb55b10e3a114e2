#include "imutrack/daemon/stream_server.hpp"

#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/epoll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "imutrack/daemon/json_protocol.hpp"
#include "imutrack/daemon/listen_address.hpp"
#include "imutrack/daemon/tcp_listener.hpp"
#include "imutrack/drivers/serial/byte_source.hpp"
#include "imutrack/logs/io_error.hpp"

namespace imutrack::daemon {

namespace {

constexpr double kAcceptPause_s = 0.1;           ///< after running out of descriptors
constexpr double kResourceLogInterval_s = 10.0;  ///< at most one warning about it this often
constexpr int kSendBufferBytes = 64 * 1024;
constexpr char kStalled = 2;  ///< in handle()'s gone_: closed for reading nothing (1: it left)

[[noreturn]] void fail(const std::string& address, const std::string& what) {
  throw IoError(address + ": cannot listen: " + what + ": " + std::strerror(errno));
}

}  // namespace

void StreamServer::listen_unix(const std::string& address, unsigned mode) {
  unix_path_ = address.substr(5);
  sockaddr_un sa{};
  sa.sun_family = AF_UNIX;
  if (unix_path_.empty() || unix_path_.size() >= sizeof sa.sun_path) {
    errno = ENAMETOOLONG;
    fail(address, "bad socket path");
  }
  std::memcpy(sa.sun_path, unix_path_.c_str(), unix_path_.size() + 1);
  // Only a stale socket (one nobody listens on) is removed: any other file at the path is the
  // user's, and a live socket is another daemon's.
  struct stat st {};
  if (::lstat(unix_path_.c_str(), &st) == 0) {
    if (!S_ISSOCK(st.st_mode)) {
      errno = EEXIST;
      fail(address, "the path exists and is not a socket (not removed)");
    }
    const int probe = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    const bool live =
        probe >= 0 && ::connect(probe, reinterpret_cast<sockaddr*>(&sa), sizeof sa) == 0;
    const int probe_errno = errno;
    if (probe >= 0) ::close(probe);
    if (live) {
      errno = EADDRINUSE;
      fail(address, "another daemon is listening on it");
    }
    if (probe_errno != ECONNREFUSED) {
      errno = probe_errno;
      fail(address, "cannot tell whether the socket there is stale");
    }
    ::unlink(unix_path_.c_str());
  }
  listen_fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (listen_fd_ < 0) fail(address, "socket");
  // bind() creates the socket file with the umask's mode; the umask is set for that one call so
  // no other mode exists even for an instant (the daemon has no other thread yet).
  const mode_t previous = ::umask(static_cast<mode_t>(~mode & 0777));
  const int bound = ::bind(listen_fd_, reinterpret_cast<sockaddr*>(&sa), sizeof sa);
  ::umask(previous);
  if (bound != 0) fail(address, "bind");
  if (::chmod(unix_path_.c_str(), static_cast<mode_t>(mode)) != 0) fail(address, "chmod");
  if (::lstat(unix_path_.c_str(), &st) == 0) {
    unix_device_ = st.st_dev;
    unix_inode_ = st.st_ino;
  }
  bound_ = address;
}

void StreamServer::listen_tcp(const std::string& address, const ListenAddress& where) {
  try {
    listen_fd_ = bind_tcp(where);
  } catch (const std::invalid_argument& e) {
    throw IoError(address + ": cannot listen: " + e.what());
  }
  if (listen_fd_ < 0) fail(address, "bind");
  describe_bound_socket();
}

void StreamServer::describe_bound_socket() {
  sockaddr_storage got{};
  socklen_t got_len = sizeof got;
  ::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&got), &got_len);
  if (got.ss_family == AF_UNIX) {
    bound_ = std::string("unix:") + reinterpret_cast<sockaddr_un*>(&got)->sun_path;
    return;
  }
  char host[NI_MAXHOST], port[NI_MAXSERV];
  ::getnameinfo(reinterpret_cast<sockaddr*>(&got), got_len, host, sizeof host, port, sizeof port,
                NI_NUMERICHOST | NI_NUMERICSERV);
  port_ = bound_port(listen_fd_);
  bound_ =
      (got.ss_family == AF_INET6 ? "[" + std::string(host) + "]" : std::string(host)) + ":" + port;
}

void StreamServer::open_epoll() {
  epoll_fd_ = ::epoll_create1(EPOLL_CLOEXEC);
  if (epoll_fd_ < 0) fail(bound_.empty() ? "the stream server" : bound_, "epoll_create1");
  ready_.resize(std::max<std::size_t>(max_clients_, 1));
}

StreamServer::StreamServer(int listening_fd, std::size_t max_clients)
    : listen_fd_(listening_fd), max_clients_(max_clients) {
  open_epoll();
  // Already bound and listening (systemd's socket unit owns its address and its file): only made
  // non-blocking here, and never unlinked.
  const int flags = ::fcntl(listen_fd_, F_GETFL);
  if (flags < 0 || ::fcntl(listen_fd_, F_SETFL, flags | O_NONBLOCK) != 0) {
    fail("the socket systemd passed", "fcntl");
  }
  ::fcntl(listen_fd_, F_SETFD, FD_CLOEXEC);
  describe_bound_socket();
}

StreamServer::StreamServer(const std::string& address, std::size_t max_clients,
                           unsigned unix_socket_mode)
    : max_clients_(max_clients) {
  open_epoll();
  ListenAddress where;
  try {
    where = parse_listen_address(address);
  } catch (const std::invalid_argument& e) {
    throw IoError(std::string("cannot listen on ") + e.what());
  }
  if (where.kind == ListenAddress::Kind::unix_socket) {
    listen_unix(address, unix_socket_mode);
  } else {
    listen_tcp(address, where);
  }
  // The kernel's cap on the queue of connections not yet accepted: a burst of connects waits for
  // the next round of the loop, not for a SYN retry a second later.
  if (::listen(listen_fd_, SOMAXCONN) != 0) fail(address, "listen");
}

StreamServer::~StreamServer() {
  clients_.clear();
  if (listen_fd_ >= 0) ::close(listen_fd_);
  if (epoll_fd_ >= 0) ::close(epoll_fd_);
  // Removed only if it is still ours (not another daemon's that replaced it).
  struct stat st {};
  if (!unix_path_.empty() && ::lstat(unix_path_.c_str(), &st) == 0 && st.st_dev == unix_device_ &&
      st.st_ino == unix_inode_) {
    ::unlink(unix_path_.c_str());
  }
}

void StreamServer::add_pollfds(std::vector<pollfd>& fds) const {
  const bool accepting = host_monotonic_s() >= accept_paused_until_s_;
  fds.push_back({listen_fd_, static_cast<short>(accepting ? POLLIN : 0), 0});
  fds.push_back({epoll_fd_, POLLIN, 0});
}

void StreamServer::watch_output(ClientConnection& c) {
  // Told when a blocked socket takes bytes again; level-triggered, so only while blocked.
  const bool wanted = c.blocked();
  if (wanted == c.polling_output) return;
  epoll_event ev{};
  ev.events = EPOLLIN | (wanted ? EPOLLOUT : 0u);
  ev.data.ptr = &c;
  ::epoll_ctl(epoll_fd_, EPOLL_CTL_MOD, c.fd(), &ev);
  c.polling_output = wanted;
}

void StreamServer::flush_clients() {
  for (auto& c : clients_) {
    if (!c->has_output() || c->blocked()) continue;
    c->flush();  // a client gone is noticed by the next handle()
    watch_output(*c);
  }
}

void StreamServer::collect_ready_clients() {
  const int n = ::epoll_wait(epoll_fd_, ready_.data(), static_cast<int>(ready_.size()), 0);
  for (int i = 0; i < n; ++i) {
    static_cast<ClientConnection*>(ready_[static_cast<std::size_t>(i)].data.ptr)->ready_events =
        ready_[static_cast<std::size_t>(i)].events;
  }
}

void StreamServer::accept_clients() {
  for (;;) {
    const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) {
      if (errno == EMFILE || errno == ENFILE || errno == ENOBUFS || errno == ENOMEM) {
        pause_accepting(errno);
      }
      return;
    }
    if (clients_.size() >= max_clients_) {
      ++refused_clients_;
      const std::string refusal = format_error("too many clients (the limit is " +
                                               std::to_string(max_clients_) + "): closing");
      [[maybe_unused]] const ssize_t n =
          ::send(fd, refusal.data(), refusal.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
      ::close(fd);
      continue;
    }
    // Estimates are small lines sent as they are made: Nagle's algorithm would hold them back
    // for the peer's delayed ACK, 40 ms at a time.
    if (unix_path_.empty()) {
      const int one = 1;
      ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    }
    // A fixed send buffer (no autotuning, which grows one to megabytes): a client that stops
    // reading fills it within a fraction of a second and then costs no more copies into the
    // kernel; the client's own ring holds 256 KiB more. 64 KiB is 0.2 s of ATT lines at 1 kHz.
    ::setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &kSendBufferBytes, sizeof kSendBufferBytes);
    auto client = std::make_unique<ClientConnection>(fd);
    epoll_event ev{};
    ev.events = EPOLLIN;
    ev.data.ptr = client.get();
    if (::epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, fd, &ev) != 0) continue;  // closed with client
    client->enqueue(format_version());
    client->flush();
    watch_output(*client);
    clients_.push_back(std::move(client));
  }
}

void StreamServer::pause_accepting(int error) {
  const double now = host_monotonic_s();
  accept_paused_until_s_ = now + kAcceptPause_s;
  ++resource_failures_;
  if (now - resource_logged_at_s_ >= kResourceLogInterval_s) {
    spdlog::warn(
        "cannot accept clients: {} ({} times since the last warning); pausing {} s, {} "
        "clients connected",
        std::strerror(error), resource_failures_, kAcceptPause_s, clients_.size());
    resource_logged_at_s_ = now;
    resource_failures_ = 0;
  }
}

void StreamServer::handle(const std::vector<pollfd>& fds, std::size_t first,
                          const std::function<void(ClientConnection&, std::string_view)>& on_line) {
  const bool listen_ready = fds[first].revents & POLLIN;
  // epoll's events (the same bits as poll's) for the clients it has any for: with hundreds of
  // clients that do not read, polling each on every round was most of the loop's time.
  if (fds[first + 1].revents & POLLIN) collect_ready_clients();
  std::vector<char>& gone = gone_;  // reused: no allocation per round of the loop
  gone.assign(clients_.size(), 0);
  const double now = host_monotonic_s();
  for (std::size_t i = 0; i < clients_.size(); ++i) {
    ClientConnection& c = *clients_[i];
    const std::uint32_t ev = std::exchange(c.ready_events, 0u);
    if (ev & EPOLLIN) {
      if (!c.receive([&](std::string_view line) { on_line(c, line); })) gone[i] = 1;
    } else if (ev & (EPOLLHUP | EPOLLERR)) {
      gone[i] = 1;
    }
    if (ev & EPOLLOUT) c.unblock();
    // A blocked socket is not tried again until epoll says it takes bytes.
    if (!gone[i] && !c.blocked() && !c.flush()) gone[i] = 1;
    if (!gone[i] && c.stalled_for(now) > stall_limit_s_) gone[i] = kStalled;
    if (!gone[i]) watch_output(c);
  }
  for (std::size_t i = clients_.size(); i-- > 0;) {
    if (gone[i]) {
      stalled_clients_ += gone[i] == kStalled;
      dropped_by_past_clients_ += clients_[i]->dropped_lines();
      clients_.erase(clients_.begin() + static_cast<std::ptrdiff_t>(i));  // closing leaves epoll
    }
  }
  if (listen_ready) accept_clients();
}

std::uint64_t StreamServer::dropped_lines() const {
  std::uint64_t n = dropped_by_past_clients_;
  for (const auto& c : clients_) n += c->dropped_lines();
  return n;
}

}  // namespace imutrack::daemon
