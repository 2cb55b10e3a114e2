// The stream server: listens on TCP (127.0.0.1 by default; other addresses only when asked) or a
// Unix socket ("unix:/run/imutrack.sock"), accepts any number of clients, greets each with
// VERSION, hands their request lines to the daemon and sends out what it queues. Non-blocking
// throughout; the daemon's event loop polls the descriptors it lists.
#pragma once

#include <poll.h>
#include <sys/epoll.h>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "imutrack/daemon/client_connection.hpp"
#include "imutrack/daemon/listen_address.hpp"

namespace imutrack::daemon {

class StreamServer {
 public:
  /// Where to listen: "HOST:PORT", "[IPV6]:PORT" (port 0 picks a free one) or "unix:PATH"; see
  /// listen_address.hpp. A host name is resolved, and the first of its addresses that binds used.
  /// A Unix socket gets unix_socket_mode whatever the umask; a stale socket at its path is
  /// replaced, anything else there (a file, a live daemon's socket) is refused.
  /// Throws IoError naming the address if it cannot listen.
  /// At most max_clients at once: one more is sent an ERROR saying so, and closed.
  StreamServer(const std::string& address, std::size_t max_clients, unsigned unix_socket_mode);
  /// Serves on a socket that is already bound and listening (systemd's socket activation).
  StreamServer(int listening_fd, std::size_t max_clients);
  ~StreamServer();

  /// The address actually bound, e.g. "127.0.0.1:40711" (with the port chosen for port 0).
  const std::string& bound_address() const { return bound_; }
  int port() const { return port_; }

  /// Appends the descriptors to poll: the listening socket and the epoll set of the clients
  /// (polled as one descriptor, so a round costs what is ready, not the number of clients).
  void add_pollfds(std::vector<pollfd>& fds) const;
  /// Handles poll's results for the descriptors add_pollfds listed (from fds[first] on).
  /// on_line(client, line) is called for each request line.
  void handle(const std::vector<pollfd>& fds, std::size_t first,
              const std::function<void(ClientConnection&, std::string_view)>& on_line);
  /// Sends what the clients that are not blocked have queued (this round's estimates).
  void flush_clients();

  std::vector<std::unique_ptr<ClientConnection>>& clients() { return clients_; }
  std::uint64_t dropped_lines() const;  ///< over all clients, current and past
  std::uint64_t refused_clients() const { return refused_clients_; }  ///< over the limit
  /// A client whose socket has taken nothing for longer than this, s, while output waited for
  /// it, is closed (default 10 s: a reader that is alive takes something well within that).
  void set_stall_limit(double seconds) { stall_limit_s_ = seconds; }
  std::uint64_t stalled_clients() const { return stalled_clients_; }  ///< closed for it

 private:
  void accept_clients();
  void listen_unix(const std::string& address, unsigned mode);
  void listen_tcp(const std::string& address, const ListenAddress& where);
  void describe_bound_socket();  ///< bound_ and port_ from the socket itself
  void pause_accepting(int error);
  void open_epoll();
  /// epoll asks for EPOLLOUT exactly while the client is blocked.
  void watch_output(ClientConnection& c);
  void collect_ready_clients();  ///< epoll's events into each client's ready_events

  int listen_fd_ = -1;
  std::string bound_;
  std::string unix_path_;
  std::uint64_t unix_device_ = 0, unix_inode_ = 0;  ///< the socket file this server created
  int port_ = 0;
  std::size_t max_clients_;
  std::vector<std::unique_ptr<ClientConnection>> clients_;
  std::uint64_t refused_clients_ = 0;
  double stall_limit_s_ = 10.0;
  std::uint64_t stalled_clients_ = 0;
  /// Out of descriptors (EMFILE, ENFILE) or memory: the listening socket stays readable, so
  /// accepting pauses until then (steady-clock seconds) instead of spinning, and says so at most
  /// once every kResourceLogInterval_s.
  double accept_paused_until_s_ = 0.0;
  double resource_logged_at_s_ = -1e300;
  std::uint64_t resource_failures_ = 0;
  std::uint64_t dropped_by_past_clients_ = 0;
  std::vector<char> gone_;  ///< per client, in handle(): closed this round
  int epoll_fd_ = -1;       ///< the clients' sockets
  std::vector<epoll_event> ready_;
};

}  // namespace imutrack::daemon
