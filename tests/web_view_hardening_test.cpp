// The web view against what an attacker or a broken client sends: only the page's own files are
// served, the Host header must name this machine, a body is refused without being held, a
// pipelined request is refused by the close, and slow senders cannot keep a page from loading.
// Raw sockets on loopback; every wait has a deadline and ends on what it waits for.
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "imutrack/logs/io_error.hpp"
#include "imutrack/web/live_view.hpp"
#include "support/local_view.hpp"
#include "support/temp_dir.hpp"

namespace imutrack::web {
namespace {

using Clock = std::chrono::steady_clock;

using testing::local_view;
using testing::port_of;

int connect_to(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  EXPECT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  return fd;
}

// Everything the server sends until it closes (or `timeout_s` passes).
std::string read_until_closed(int fd, double timeout_s = 5.0) {
  std::string got;
  const auto until = Clock::now() + std::chrono::duration<double>(timeout_s);
  char buffer[65536];
  while (Clock::now() < until) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 100) <= 0) continue;
    const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
    if (n <= 0) break;
    got.append(buffer, static_cast<std::size_t>(n));
  }
  return got;
}

// One request's whole answer, from a fresh connection.
std::string request_once(int port, const std::string& request) {
  const int fd = connect_to(port);
  [[maybe_unused]] const ssize_t sent = ::send(fd, request.data(), request.size(), MSG_NOSIGNAL);
  std::string answer = read_until_closed(fd);
  ::close(fd);
  return answer;
}

std::string get(int port, const std::string& target, const std::string& host) {
  return request_once(port, "GET " + target + " HTTP/1.1\r\nHost: " + host + "\r\n\r\n");
}

std::string status_line(const std::string& answer) {
  return answer.substr(0, answer.find("\r\n"));
}

TEST(WebViewHardening, OnlyThePagesOwnFilesAreServed) {
  LiveView view(local_view());
  const int port = port_of(view);
  const std::string host = "127.0.0.1:" + std::to_string(port);
  EXPECT_EQ(status_line(get(port, "/view.js", host)), "HTTP/1.1 200 OK");
  EXPECT_EQ(status_line(get(port, "/three.js", host)), "HTTP/1.1 200 OK");
  for (const std::string target :
       {"/three/three.module.js", "/view.js%00.html", "/../etc/passwd", "/%2e%2e/etc/passwd",
        "/view.js/", "//etc/passwd", "/index.html%2f..%2f..%2fetc%2fpasswd"}) {
    EXPECT_EQ(status_line(get(port, target, host)), "HTTP/1.1 404 Not Found") << target;
  }
  // A page folder whose file links out of it is refused at start.
  testing::TempDir dir;
  for (const char* name : {"index.html", "style.css"}) {
    std::filesystem::copy_file(std::string(IMUTRACK_SOURCE_DIR) + "/web/page/" + name,
                               dir.file(name));
  }
  std::filesystem::create_symlink("/etc/passwd", dir.file("view.js"));
  LiveViewConfig linked = local_view();
  linked.page_dir = dir.path().string();
  try {
    LiveView refused(linked);
    ADD_FAILURE() << "a page file linking to /etc/passwd was accepted";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("leads out of the page's folder"), std::string::npos)
        << e.what();
  }
}

TEST(WebViewHardening, TheHostHeaderMustNameThisMachine) {
  LiveView view(local_view());
  const int port = port_of(view);
  const std::string p = std::to_string(port);
  for (const std::string& host : {"127.0.0.1:" + p, "localhost:" + p, "LOCALHOST:" + p}) {
    EXPECT_EQ(status_line(get(port, "/", host)), "HTTP/1.1 200 OK") << host;
  }
  // A name another site's DNS could point here (rebinding), another port, none at all.
  for (const std::string& host : {"evil.example:" + p, "127.0.0.1.nip.io:" + p,
                                  "127.0.0.1:" + std::to_string(port + 1), std::string()}) {
    EXPECT_EQ(status_line(get(port, "/events", host)), "HTTP/1.1 421 Misdirected Request") << host;
  }
  EXPECT_EQ(status_line(request_once(port, "GET / HTTP/1.1\r\n\r\n")),
            "HTTP/1.1 421 Misdirected Request");
  EXPECT_EQ(view.pages_streaming(), 0u);
}

TEST(WebViewHardening, ABodyIsRefusedWithoutBeingHeld) {
  LiveView view(local_view());
  const int port = port_of(view);
  const int fd = connect_to(port);
  const std::string head = "POST / HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) +
                           "\r\nContent-Length: 209715200\r\n\r\n";
  ASSERT_EQ(::send(fd, head.data(), head.size(), MSG_NOSIGNAL), static_cast<ssize_t>(head.size()));
  // 200 MiB announced: the answer comes, and the connection closes, long before it is sent.
  const std::string megabyte(1 << 20, 'x');
  std::size_t sent = 0;
  for (int i = 0; i < 200; ++i) {
    const ssize_t n = ::send(fd, megabyte.data(), megabyte.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n <= 0) break;
    sent += static_cast<std::size_t>(n);
  }
  EXPECT_LT(sent, std::size_t{64} << 20);
  const std::string answer = read_until_closed(fd);
  ::close(fd);
  EXPECT_EQ(status_line(answer), "HTTP/1.1 413 Content Too Large") << answer.substr(0, 200);
  EXPECT_EQ(status_line(request_once(
                port, "DELETE / HTTP/1.1\r\nHost: localhost:" + std::to_string(port) + "\r\n\r\n")),
            "HTTP/1.1 405 Method Not Allowed");
}

TEST(WebViewHardening, APipelinedSecondRequestIsRefusedByTheClose) {
  LiveView view(local_view());
  const int port = port_of(view);
  const std::string one =
      "GET /flags.json HTTP/1.1\r\nHost: localhost:" + std::to_string(port) + "\r\n\r\n";
  const std::string answer = request_once(port, one + one);
  EXPECT_EQ(answer.find("HTTP/1.1 200 OK"), 0u);
  EXPECT_EQ(answer.find("HTTP/1.1", 1), std::string::npos) << "a second answer came";
  EXPECT_NE(answer.find("Connection: close\r\n"), std::string::npos);
}

TEST(WebViewHardening, SlowSendersCannotKeepAPageFromLoading) {
  LiveViewConfig config = local_view();
  config.head_timeout_s = 0.5;
  LiveView view(config);
  const int port = port_of(view);
  // 100 connections that send the start of a head and nothing more (one line a second would
  // hold a thread of cpp-httplib's each, and 20 of them locked every page out).
  std::vector<int> slow;
  for (int i = 0; i < 100; ++i) {
    slow.push_back(connect_to(port));
    ::send(slow.back(), "GET / HTTP/1.1\r\n", 16, MSG_NOSIGNAL);
  }
  const auto before = Clock::now();
  const std::string page = get(port, "/", "127.0.0.1:" + std::to_string(port));
  EXPECT_EQ(status_line(page), "HTTP/1.1 200 OK");
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - before).count(), 1.0);
  // Those that were let in are closed once their head is late.
  const auto until = Clock::now() + std::chrono::seconds(5);
  while (view.connections() > 0 && Clock::now() < until) {
    pollfd p{slow.back(), POLLIN, 0};
    ::poll(&p, 1, 50);
  }
  EXPECT_EQ(view.connections(), 0u);
  for (const int fd : slow) ::close(fd);
  // A head longer than any page sends is closed without being read to its end.
  const std::string huge = "GET / HTTP/1.1\r\nX-Pad: " + std::string(20000, 'a') + "\r\n\r\n";
  EXPECT_EQ(request_once(port, huge), "");
}

}  // namespace
}  // namespace imutrack::web
