#include "http_connection.hpp"

#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>

namespace imutrack::web {

HttpConnection::HttpConnection(int fd_, std::string peer_, double now_s)
    : fd(fd_), peer(std::move(peer_)), opened_s(now_s), progress_s(now_s) {}

HttpConnection::~HttpConnection() {
  ::close(fd);
}

bool HttpConnection::receive(std::size_t limit) {
  char buffer[4096];
  while (in.size() < limit) {
    const ssize_t n = ::recv(fd, buffer, std::min(sizeof buffer, limit - in.size()), MSG_DONTWAIT);
    if (n > 0) {
      in.append(buffer, static_cast<std::size_t>(n));
      continue;
    }
    if (n == 0) peer_closed = true;
    return n == 0 || errno == EAGAIN || errno == EINTR;
  }
  return true;
}

bool HttpConnection::send_some(double now_s) {
  while (sent < out.size()) {
    const ssize_t n = ::send(fd, out.data() + sent, out.size() - sent, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n > 0) {
      sent += static_cast<std::size_t>(n);
      progress_s = now_s;
      continue;
    }
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) return true;
    return false;
  }
  out.clear();
  sent = 0;
  return true;
}

void HttpConnection::queue(std::string_view bytes, double now_s) {
  if (!has_output()) progress_s = now_s;
  out.append(bytes);
}

}  // namespace imutrack::web
