#include "imutrack/daemon/client_connection.hpp"

#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace imutrack::daemon {

ClientConnection::ClientConnection(int fd) : fd_(fd) {}

ClientConnection::~ClientConnection() {
  ::close(fd_);
}

void ClientConnection::enqueue(std::string_view line) {
  if (line.size() > kOutputBytes) return;
  if (output_.size() - tail_ < line.size() && head_ > 0) {
    std::memmove(output_.data(), output_.data() + head_, tail_ - head_);
    tail_ -= head_;
    head_ = 0;
  }
  // The buffer grows as a client falls behind, doubling up to its bound: an idle client costs
  // a few hundred bytes, not the bound.
  if (output_.size() - tail_ < line.size() && output_.size() < kOutputBytes) {
    output_.resize(std::min(kOutputBytes, std::max(tail_ + line.size(), 2 * output_.size())));
  }
  // Still no room: drop the oldest unsent lines (the line already being sent is finished first).
  std::size_t keep_from = head_;
  if (head_line_started_) {
    const void* nl = std::memchr(output_.data() + head_, '\n', tail_ - head_);
    keep_from =
        nl ? static_cast<std::size_t>(static_cast<const char*>(nl) - output_.data()) + 1 : tail_;
  }
  std::size_t drop_to = keep_from;
  while (output_.size() - (tail_ - (drop_to - keep_from)) < line.size() && drop_to < tail_) {
    const void* nl = std::memchr(output_.data() + drop_to, '\n', tail_ - drop_to);
    drop_to =
        nl ? static_cast<std::size_t>(static_cast<const char*>(nl) - output_.data()) + 1 : tail_;
    ++dropped_lines_;
  }
  if (drop_to > keep_from) {
    std::memmove(output_.data() + keep_from, output_.data() + drop_to, tail_ - drop_to);
    tail_ -= drop_to - keep_from;
    if (head_ > 0 || tail_ + line.size() > output_.size()) {
      std::memmove(output_.data(), output_.data() + head_, tail_ - head_);
      tail_ -= head_;
      head_ = 0;
    }
  }
  if (output_.size() - tail_ < line.size()) return;  // cannot happen: the buffer holds the line
  std::memcpy(output_.data() + tail_, line.data(), line.size());
  tail_ += line.size();
}

bool ClientConnection::flush() {
  while (head_ < tail_) {
    const ssize_t n =
        ::send(fd_, output_.data() + head_, tail_ - head_, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n > 0) {
      const char* sent_end = output_.data() + head_ + n;
      head_ += static_cast<std::size_t>(n);
      head_line_started_ = head_ < tail_ && sent_end[-1] != '\n';
      continue;
    }
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) return true;
    return false;
  }
  head_ = tail_ = 0;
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
