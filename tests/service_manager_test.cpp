// The daemon under systemd, as far as this machine allows without systemd itself: the messages a
// Type=notify unit waits for, received on a NOTIFY_SOCKET this test listens on, and a listening
// socket handed over the LISTEN_FDS way, served instead of --listen.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "imutrack/daemon/protocol_client.hpp"
#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

namespace imutrack {
namespace {

// `imutrack run` on an absent device (it keeps retrying), with these environment variables and,
// if listening_fd >= 0, that socket as descriptor 3 with LISTEN_PID set to the child's own pid.
pid_t start_daemon(const std::vector<std::string>& env, int listening_fd,
                   const std::string& listen) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    for (const std::string& e : env) ::putenv(const_cast<char*>(e.c_str()));
    if (listening_fd >= 0) {
      // dup2 clears close-on-exec on the copy, but not when the socket is descriptor 3 already.
      if (listening_fd == 3) {
        ::fcntl(3, F_SETFD, 0);
      } else {
        ::dup2(listening_fd, 3);
      }
      ::setenv("LISTEN_FDS", "1", 1);
      ::setenv("LISTEN_PID", std::to_string(::getpid()).c_str(), 1);
    }
    ::execl(IMUTRACK_BINARY, IMUTRACK_BINARY, "run", "--device", "/dev/imutrack-absent",
            "--protocol", "mip", "--listen", listen.c_str(), "--log-level", "error", nullptr);
    ::_exit(127);
  }
  return pid;
}

// The datagrams on a NOTIFY_SOCKET, each a message such as "READY=1\nSTATUS=...".
class NotifySocket {
 public:
  explicit NotifySocket(const std::string& path) : path_(path) {
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un sa{};
    sa.sun_family = AF_UNIX;
    std::strncpy(sa.sun_path, path.c_str(), sizeof sa.sun_path - 1);
    EXPECT_EQ(::bind(fd_, reinterpret_cast<sockaddr*>(&sa), sizeof sa), 0) << std::strerror(errno);
  }
  ~NotifySocket() { ::close(fd_); }
  /// The next message, or empty after timeout_s.
  std::string next(double timeout_s) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(timeout_s * 1000)) <= 0) return {};
    char buf[4096];
    const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
    return n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string();
  }

 private:
  std::string path_;
  int fd_ = -1;
};

TEST(ServiceManager, ReadinessWatchdogAndStoppingReachTheNotifySocket) {
  testing::TempDir dir;
  const std::string path = dir.file("notify");
  NotifySocket notify(path);
  testing::ScopedProcess daemon(
      start_daemon({"NOTIFY_SOCKET=" + path, "WATCHDOG_USEC=200000"}, -1, "127.0.0.1:0"));
  const std::string ready = notify.next(10.0);
  EXPECT_EQ(ready.rfind("READY=1\n", 0), 0u) << ready;
  EXPECT_NE(ready.find("STATUS=listening on 127.0.0.1:"), std::string::npos) << ready;
  // Pings at half of WatchdogSec (0.1 s), from the event loop, while the device is still absent.
  int pings = 0;
  const auto start = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - start < std::chrono::milliseconds(700)) {
    if (notify.next(0.5) == "WATCHDOG=1") ++pings;
  }
  EXPECT_GE(pings, 3);
  ::kill(daemon.pid(), SIGTERM);
  std::string last;
  for (std::string m; !(m = notify.next(5.0)).empty();) {
    last = m;
    if (m == "STOPPING=1") break;
  }
  EXPECT_EQ(last, "STOPPING=1");
  EXPECT_EQ(daemon.stop(), 0);
}

TEST(ServiceManager, ASocketPassedByLISTEN_FDSIsServedInsteadOfListen) {
  const int listener = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(listener, reinterpret_cast<sockaddr*>(&sa), sizeof sa), 0);
  ASSERT_EQ(::listen(listener, 16), 0);
  socklen_t len = sizeof sa;
  ::getsockname(listener, reinterpret_cast<sockaddr*>(&sa), &len);
  const std::string address = "127.0.0.1:" + std::to_string(ntohs(sa.sin_port));
  // A --listen that cannot be bound: only the passed socket can serve.
  testing::ScopedProcess daemon(start_daemon({}, listener, "unix:/nonexistent-dir/imutrack.sock"));
  ::close(listener);
  {
    daemon::ProtocolClient client(address, 0, 5.0);
    const auto version = client.wait_for("VERSION", 5.0);
    ASSERT_TRUE(version);
    client.send("?DEVICE;\n");
    const auto device = client.wait_for("DEVICE", 5.0);
    ASSERT_TRUE(device);
    EXPECT_EQ((*device)["connected"], false);
  }
  EXPECT_EQ(daemon.stop(), 0);
}

}  // namespace
}  // namespace imutrack
