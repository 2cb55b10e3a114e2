#include "imutrack/web/live_view.hpp"

#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "http_connection.hpp"
#include "imutrack/daemon/listen_address.hpp"
#include "imutrack/daemon/tcp_listener.hpp"
#include "imutrack/drivers/serial/byte_source.hpp"
#include "imutrack/logs/io_error.hpp"
#include "imutrack/logs/option_error.hpp"
#include "page_files.hpp"

namespace imutrack::web {

namespace {

// The bytes of one Server-Sent Event: "event: NAME\ndata: LINE\n\n", the line without its
// newline (a protocol line is one line of JSON, so it needs no further escaping).
void append_event(std::string& out, std::string_view name, std::string_view line) {
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.remove_suffix(1);
  out.append("event: ").append(name).append("\ndata: ").append(line).append("\n\n");
}

std::string status_response(int status, const char* reason, std::string_view text,
                            std::string_view extra_headers = {}) {
  return "HTTP/1.1 " + std::to_string(status) + " " + reason +
         "\r\nContent-Type: text/plain; charset=utf-8\r\nContent-Length: " +
         std::to_string(text.size()) + "\r\n" + std::string(extra_headers) +
         "Connection: close\r\n\r\n" + std::string(text);
}

std::string peer_address(const sockaddr_storage& a) {
  char host[NI_MAXHOST] = "";
  ::getnameinfo(reinterpret_cast<const sockaddr*>(&a), sizeof a, host, sizeof host, nullptr, 0,
                NI_NUMERICHOST);
  return host;
}

// A socket send buffer this small (and no autotuning) makes a page that stopped reading show
// within seconds: what the network holds for it fills, and its bytes wait.
constexpr int kSendBufferBytes = 32 * 1024;
constexpr std::size_t kMaxConnections = 256;  ///< from every address together

}  // namespace

LiveView::LiveView(LiveViewConfig config) : config_(std::move(config)) {
  daemon::ListenAddress where;
  try {
    where = daemon::parse_listen_address(config_.address);
  } catch (const std::invalid_argument& e) {
    throw OptionError("address", config_.address + ": " + e.what());
  }
  if (where.kind != daemon::ListenAddress::Kind::tcp) {
    throw OptionError("address", config_.address + ": expected HOST:PORT (a web page needs TCP)");
  }
  files_ = std::make_unique<PageFiles>(config_.page_dir, config_.three_js_path);
  listen_on(where);
  const bool v6 = where.host.find(':') != std::string::npos;
  url_ = "http://" + (v6 ? "[" + where.host + "]" : where.host) + ":" + std::to_string(port_) + "/";
  wake_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  thread_ = std::thread([this] { run(); });
}

void LiveView::listen_on(const daemon::ListenAddress& where) {
  try {
    listen_fd_ = daemon::bind_tcp(where);
  } catch (const std::invalid_argument& e) {
    throw OptionError("address", config_.address + ": " + e.what());
  }
  if (listen_fd_ < 0 || ::listen(listen_fd_, SOMAXCONN) != 0) {
    throw IoError("the web view cannot listen on " + config_.address +
                  " (in use, or not an address of this machine)");
  }
  port_ = daemon::bound_port(listen_fd_);
}

LiveView::~LiveView() {
  stopping_.store(true);
  const std::uint64_t one = 1;
  [[maybe_unused]] const ssize_t n = ::write(wake_fd_, &one, sizeof one);
  if (thread_.joinable()) thread_.join();
  connections_.clear();
  ::close(listen_fd_);
  ::close(wake_fd_);
}

void LiveView::on_estimate(const Estimate&, std::string_view att_line) noexcept {
  estimate_.put(att_line);
}

void LiveView::on_device(std::string_view device_line) noexcept {
  device_.put(device_line);
}

// Every connection in one loop, woken by its sockets, by stopping, and once a display period
// for the event streams.
void LiveView::run() {
  std::vector<pollfd> fds;
  const double period_s = 1.0 / config_.rate_hz;
  double next_tick_s = host_monotonic_s();
  while (!stopping_.load()) {
    fds.clear();
    fds.push_back({wake_fd_, POLLIN, 0});
    fds.push_back({listen_fd_, POLLIN, 0});
    for (const auto& c : connections_) {
      const bool wants_in = c->state == HttpConnection::State::reading;
      fds.push_back({c->fd,
                     static_cast<short>((wants_in ? POLLIN : 0) | (c->has_output() ? POLLOUT : 0)),
                     0});
    }
    const double wait_s = std::clamp(next_tick_s - host_monotonic_s(), 0.0, 0.25);
    ::poll(fds.data(), fds.size(), static_cast<int>(wait_s * 1000) + 1);
    const double now = host_monotonic_s();
    const bool tick = now >= next_tick_s;
    if (tick) next_tick_s = std::max(next_tick_s + period_s, now);
    for (std::size_t i = connections_.size(); i-- > 0;) {
      HttpConnection& c = *connections_[i];
      if (tick && c.state == HttpConnection::State::streaming) stream_to(c, now);
      if (!serve(c, fds[2 + i].revents, now)) close_connection(i);
    }
    if (fds[1].revents & POLLIN) accept_connections(now);
  }
}

void LiveView::accept_connections(double now_s) {
  for (;;) {
    sockaddr_storage from{};
    socklen_t length = sizeof from;
    const int fd = ::accept4(listen_fd_, reinterpret_cast<sockaddr*>(&from), &length,
                             SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) return;
    std::string peer = peer_address(from);
    if (!make_room_for(peer)) {
      ::close(fd);
      continue;
    }
    ::setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &kSendBufferBytes, sizeof kSendBufferBytes);
    connections_.push_back(std::make_unique<HttpConnection>(fd, std::move(peer), now_s));
    open_.store(connections_.size());
  }
}

bool LiveView::serve(HttpConnection& c, short events, double now_s) {
  if (events & (POLLERR | POLLNVAL)) return false;
  if (c.state == HttpConnection::State::reading) {
    if ((events & (POLLIN | POLLHUP)) && !c.receive(kMaxRequestHead)) return false;
    if (const auto end = request_head_end(c.in)) {
      answer(c, parse_request_head(std::string_view(c.in).substr(0, *end)), now_s);
    } else if (c.peer_closed || c.in.size() >= kMaxRequestHead ||
               now_s - c.opened_s > config_.head_timeout_s) {
      return false;  // a head too long, or that never ends: a slow sender holds nothing for long
    }
  } else if (events & POLLHUP) {
    return false;
  }
  if (!c.send_some(now_s)) return false;
  if (c.has_output() && now_s - c.progress_s > config_.write_timeout_s) return false;
  // An answer ends the connection once it is sent.
  return c.state != HttpConnection::State::answering || c.has_output();
}

// One answer, then the connection closes: a page's requests are few, and a pipelined second one
// is refused by the close rather than left unanswered.
void LiveView::answer(HttpConnection& c, const std::optional<RequestHead>& head, double now_s) {
  c.state = HttpConnection::State::answering;  // `head` looks into c.in: kept until the answer
  if (!head) {
    c.queue(status_response(400, "Bad Request", "not an HTTP/1.x request this view takes\n"),
            now_s);
  } else if (!host_names_this_server(head->host, port_)) {
    c.queue(status_response(421, "Misdirected Request",
                            "this page is served as http://localhost:" + std::to_string(port_) +
                                "/ or by the machine's address\n"),
            now_s);
  } else if (head->has_body) {
    c.queue(status_response(413, "Content Too Large", "the view takes no request body\n"), now_s);
  } else if (head->method != "GET" && head->method != "HEAD") {
    c.queue(status_response(405, "Method Not Allowed", "GET only\n", "Allow: GET, HEAD\r\n"),
            now_s);
  } else if (request_path(head->target) == "/events" && head->method == "GET") {
    start_stream(c, now_s);
  } else if (const PageFile* file = files_->find(request_path(head->target))) {
    c.queue("HTTP/1.1 200 OK\r\nContent-Type: " + file->content_type +
                "\r\nContent-Length: " + std::to_string(file->body.size()) +
                "\r\nCache-Control: no-cache\r\nConnection: close\r\n\r\n",
            now_s);
    if (head->method == "GET") c.queue(file->body, now_s);
  } else {
    c.queue(status_response(404, "Not Found", "no such page\n"), now_s);
  }
}

void LiveView::start_stream(HttpConnection& c, double now_s) {
  if (streams_.load() >= config_.max_pages) {
    c.queue(status_response(503, "Service Unavailable", "too many pages open (--http-max-pages)\n"),
            now_s);
    return;
  }
  ++streams_;
  c.state = HttpConnection::State::streaming;
  c.queue(
      "HTTP/1.1 200 OK\r\nContent-Type: text/event-stream\r\nCache-Control: no-store\r\n"
      "Connection: close\r\n\r\nretry: 1000\n\n",
      now_s);
  stream_to(c, now_s);
}

// What is new since the page's last events, when the socket has taken those: the newest
// estimate, never a backlog. A comment once a second when there is nothing else, so that the
// stream stays open through proxies and a gone page is noticed.
void LiveView::stream_to(HttpConnection& c, double now_s) {
  if (c.has_output()) return;
  std::string events;
  const std::uint64_t device = device_.take_if_newer(c.seen_device, line_);
  if (device != c.seen_device) append_event(events, "device", line_);
  c.seen_device = device;
  const std::uint64_t estimate = estimate_.take_if_newer(c.seen_estimate, line_);
  if (estimate != c.seen_estimate) append_event(events, "att", line_);
  c.seen_estimate = estimate;
  if (events.empty() && now_s - c.last_event_s >= 1.0) events = ":\n\n";
  if (events.empty()) return;
  c.queue(events, now_s);
  c.last_event_s = now_s;
}

// At a limit (connections from this address, or from all), the oldest connection of theirs still
// waiting for its head goes: a slow sender cannot hold a slot against a page that asks at once,
// and a page's own requests are answered within a round of the loop. Only when every such
// connection is answering or streaming is the new one refused.
bool LiveView::make_room_for(const std::string& peer) {
  const auto from_peer = [&](const auto& c) { return c->peer == peer; };
  const bool peer_full =
      static_cast<std::size_t>(std::count_if(connections_.begin(), connections_.end(),
                                             from_peer)) >= config_.max_connections_per_address;
  if (!peer_full && connections_.size() < kMaxConnections) return true;
  for (std::size_t i = 0; i < connections_.size(); ++i) {
    const HttpConnection& c = *connections_[i];
    if (c.state == HttpConnection::State::reading && (!peer_full || c.peer == peer)) {
      close_connection(i);
      return true;
    }
  }
  return false;
}

void LiveView::close_connection(std::size_t index) {
  if (connections_[index]->state == HttpConnection::State::streaming) --streams_;
  connections_.erase(connections_.begin() + static_cast<std::ptrdiff_t>(index));
  open_.store(connections_.size());
}

}  // namespace imutrack::web
