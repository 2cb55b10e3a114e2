#include "imutrack/daemon/client_connection.hpp"

#include "imutrack/drivers/serial/byte_source.hpp"

#include <sys/socket.h>
#include <sys/uio.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace imutrack::daemon {

ClientConnection::ClientConnection(int fd) : fd_(fd) {}

ClientConnection::~ClientConnection() {
  ::close(fd_);
}

std::size_t ClientConnection::line_length(std::size_t i) const {
  const std::size_t from = (head_ + i) % ring_.size(), unsent = size_ - i;
  const std::size_t first = std::min(unsent, ring_.size() - from);  // to the end of the ring
  if (const void* nl = std::memchr(ring_.data() + from, '\n', first)) {
    return static_cast<std::size_t>(static_cast<const char*>(nl) - (ring_.data() + from)) + 1;
  }
  if (const void* nl = std::memchr(ring_.data(), '\n', unsent - first)) {
    return first + static_cast<std::size_t>(static_cast<const char*>(nl) - ring_.data()) + 1;
  }
  return unsent;
}

void ClientConnection::copy_out(std::size_t n, char* to) const {
  const std::size_t first = std::min(n, ring_.size() - head_);
  std::memcpy(to, ring_.data() + head_, first);
  std::memcpy(to + first, ring_.data(), n - first);
}

void ClientConnection::grow(std::size_t needed) {
  // Doubling up to the bound: an idle client costs a few hundred bytes, not the bound. The ring
  // is laid out from 0 again, which happens a few times in a client's life at most.
  std::vector<char> bigger(std::min(kOutputBytes, std::max(needed, 2 * ring_.size())));
  if (size_ > 0) copy_out(size_, bigger.data());
  ring_.swap(bigger);
  head_ = 0;
}

void ClientConnection::consume(std::size_t n) {
  head_ = (head_ + n) % ring_.size();
  size_ -= n;
}

void ClientConnection::drop_oldest_line() {
  // The line already being sent is finished first: its rest leaves the ring for a buffer of its
  // own (once: after that the client gets whole lines from the ring again).
  if (head_line_started_) {
    rest_of_line_.resize(line_length(0));
    copy_out(rest_of_line_.size(), rest_of_line_.data());
    consume(rest_of_line_.size());
    head_line_started_ = false;
    if (size_ == 0) return;
  }
  consume(line_length(0));
  ++dropped_lines_;
}

void ClientConnection::enqueue(std::string_view line) {
  if (line.empty() || line.size() > kOutputBytes) return;
  if (ring_.size() - size_ < line.size() && ring_.size() < kOutputBytes) grow(size_ + line.size());
  while (ring_.size() - size_ < line.size()) drop_oldest_line();
  if (!has_output()) progress_s_ = host_monotonic_s();
  const std::size_t at = (head_ + size_) % ring_.size();
  const std::size_t first = std::min(line.size(), ring_.size() - at);
  std::memcpy(ring_.data() + at, line.data(), first);
  std::memcpy(ring_.data(), line.data() + first, line.size() - first);
  size_ += line.size();
}

bool ClientConnection::flush() {
  while (has_output()) {
    // The rest of a line being sent, then the ring in at most two pieces.
    const std::size_t first = std::min(size_, ring_.size() - head_);
    iovec pieces[3] = {{rest_of_line_.data(), rest_of_line_.size()},
                       {ring_.data() + head_, first},
                       {ring_.data(), size_ - first}};
    msghdr message{};
    message.msg_iov = pieces;
    message.msg_iovlen = 3;
    const ssize_t sent = ::sendmsg(fd_, &message, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (sent > 0) {
      std::size_t n = static_cast<std::size_t>(sent);
      const std::size_t of_rest = std::min(n, rest_of_line_.size());
      rest_of_line_.erase(0, of_rest);
      n -= of_rest;
      if (n > 0) {
        consume(n);
        head_line_started_ = size_ > 0 && ring_[(head_ + ring_.size() - 1) % ring_.size()] != '\n';
      }
      progress_s_ = host_monotonic_s();
      continue;
    }
    if (sent < 0 && (errno == EAGAIN || errno == EINTR)) {
      blocked_ = errno == EAGAIN;
      return true;
    }
    return false;
  }
  head_ = 0;
  head_line_started_ = false;
  return true;
}

bool ClientConnection::read_some(char* buffer, std::size_t size, std::size_t& got) {
  const ssize_t n = ::recv(fd_, buffer, size, MSG_DONTWAIT);
  if (n > 0) {
    got = static_cast<std::size_t>(n);
    return true;
  }
  got = 0;
  return n < 0 && (errno == EAGAIN || errno == EINTR);
}

}  // namespace imutrack::daemon
