// ClientConnection's output ring: a client that does not read loses its oldest whole lines, what
// it does read is whole lines in order, a line already begun is finished, and a socket that takes
// nothing is reported blocked and stalled.
#include "imutrack/daemon/client_connection.hpp"

#include <gtest/gtest.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <vector>

namespace imutrack::daemon {
namespace {

std::string numbered_line(std::size_t k) {
  // 100 bytes a line, so that lines straddle the ring's end at every size.
  std::string line = "line " + std::to_string(k) + " ";
  line.resize(99, 'x');
  return line + "\n";
}

// Everything the peer can read now.
std::string read_all(int fd) {
  std::string got;
  char buffer[65536];
  for (;;) {
    const ssize_t n = ::recv(fd, buffer, sizeof buffer, MSG_DONTWAIT);
    if (n <= 0) return got;
    got.append(buffer, static_cast<std::size_t>(n));
  }
}

std::vector<std::size_t> numbers_of(const std::string& text) {
  std::vector<std::size_t> out;
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t end = text.find('\n', at);
    EXPECT_NE(end, std::string::npos) << "a cut line at byte " << at;
    if (end == std::string::npos) break;
    const std::string line = text.substr(at, end - at + 1);
    const std::size_t k = std::stoul(line.substr(5));
    EXPECT_EQ(line, numbered_line(k));
    out.push_back(k);
    at = end + 1;
  }
  return out;
}

// What the peer reads while the connection sends all it holds, as the server's loop would.
std::string drain(ClientConnection& c, int peer) {
  std::string got;
  for (int round = 0; round < 1000 && c.has_output(); ++round) {
    got += read_all(peer);
    c.unblock();
    EXPECT_TRUE(c.flush());
  }
  return got + read_all(peer);
}

struct SocketPair {
  int fds[2];
  SocketPair() {
    EXPECT_EQ(::socketpair(AF_UNIX, SOCK_STREAM, 0, fds), 0);
    const int small = 4096;  // the kernel's buffer fills after a few lines
    ::setsockopt(fds[0], SOL_SOCKET, SO_SNDBUF, &small, sizeof small);
    ::setsockopt(fds[1], SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
  }
  ~SocketPair() { ::close(fds[1]); }  // fds[0] is the connection's
};

TEST(ClientConnection, AClientThatDoesNotReadGetsTheNewestWholeLinesInOrder) {
  SocketPair pair;
  ClientConnection c(pair.fds[0]);
  const std::size_t lines = 20000;  // 2 MB: eight times the bound
  for (std::size_t k = 0; k < lines; ++k) {
    c.enqueue(numbered_line(k));
    if (k % 97 == 0) {
      ASSERT_TRUE(c.flush());  // sends until the socket is full, mid-line too
    }
  }
  EXPECT_TRUE(c.blocked());
  const std::string got = drain(c, pair.fds[1]);
  const auto k = numbers_of(got);
  ASSERT_FALSE(k.empty());
  for (std::size_t i = 1; i < k.size(); ++i) ASSERT_LT(k[i - 1], k[i]);
  EXPECT_EQ(k.back(), lines - 1);  // the newest is never dropped
  EXPECT_EQ(k.size() + c.dropped_lines(), lines);
  // What the ring held at the end, its bound's worth of the newest lines, all arrive.
  const std::size_t held = ClientConnection::kOutputBytes / 100 - 1;
  ASSERT_GE(k.size(), held);
  EXPECT_EQ(k[k.size() - held], lines - held);
}

TEST(ClientConnection, ALineBegunIsFinishedBeforeAnyOther) {
  SocketPair pair;
  ClientConnection c(pair.fds[0]);
  // Fill the socket so that the next flush sends part of a line only.
  for (std::size_t k = 0; k < 400; ++k) c.enqueue(numbered_line(k));
  ASSERT_TRUE(c.flush());
  ASSERT_TRUE(c.blocked());
  const std::uint64_t dropped_before = c.dropped_lines();
  for (std::size_t k = 400; k < 6000; ++k) c.enqueue(numbered_line(k));  // the ring overflows
  EXPECT_GT(c.dropped_lines(), dropped_before);
  const std::string got = drain(c, pair.fds[1]);
  numbers_of(got);  // every line whole, the one cut by the first flush included
}

TEST(ClientConnection, OutputThatWaitsStallsAndSendingEndsTheStall) {
  SocketPair pair;
  ClientConnection c(pair.fds[0]);
  const double now =
      std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  EXPECT_EQ(c.stalled_for(now + 100), 0.0);  // nothing waiting
  for (std::size_t k = 0; k < 400; ++k) c.enqueue(numbered_line(k));
  ASSERT_TRUE(c.flush());
  EXPECT_GT(c.stalled_for(now + 100), 99.0);
  read_all(pair.fds[1]);
  c.unblock();
  ASSERT_TRUE(c.flush());
  EXPECT_LT(c.stalled_for(now + 1), 1.1);
}

}  // namespace
}  // namespace imutrack::daemon
