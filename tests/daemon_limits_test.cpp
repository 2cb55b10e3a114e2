// What no client, and no other local user or daemon, can do to the daemon: exhaust its memory or
// descriptors, make it spin, take over or delete what is at its socket path.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <spdlog/spdlog.h>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "imutrack/daemon/daemon.hpp"
#include "imutrack/daemon/protocol_client.hpp"
#include "imutrack/logs/io_error.hpp"
#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

namespace imutrack {
namespace {

using daemon::ProtocolClient;
using nlohmann::json;

// A daemon on a device that is never there: the loop, the server and the requests, no samples.
struct IdleDaemon {
  std::unique_ptr<daemon::Daemon> daemon;
  std::thread loop;
  explicit IdleDaemon(daemon::DaemonConfig config) {
    spdlog::set_level(spdlog::level::warn);
    config.device = "/dev/imutrack-absent";
    config.protocol = "mip";
    daemon = std::make_unique<daemon::Daemon>(config);
    loop = std::thread([this] { daemon->run(); });
  }
  ~IdleDaemon() {
    daemon->stop();
    loop.join();
  }
};

daemon::DaemonConfig on_socket(const std::string& path) {
  daemon::DaemonConfig config;
  config.listen = "unix:" + path;
  return config;
}

std::string what_refuses(const daemon::DaemonConfig& config) {
  try {
    IdleDaemon d(config);
  } catch (const IoError& e) {
    return e.what();
  }
  return "";
}

TEST(DaemonSocket, HasTheModeAskedForWhateverTheUmask) {
  testing::TempDir dir;
  const mode_t previous = ::umask(0);  // the most permissive umask a service could inherit
  for (const unsigned mode : {0660u, 0600u}) {
    auto config = on_socket(dir.file("imutrack.sock"));
    config.socket_mode = mode;
    IdleDaemon d(config);
    struct stat st {};
    ASSERT_EQ(::lstat(dir.file("imutrack.sock").c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 0777, mode);
  }
  ::umask(previous);
}

TEST(DaemonSocket, RemovesOnlyAStaleSocketAndNeverTakesOverALiveOne) {
  testing::TempDir dir;
  const std::string path = dir.file("imutrack.sock");
  // A regular file at the path is the user's: refused, and left as it was.
  dir.write("imutrack.sock", "not a socket\n");
  EXPECT_NE(what_refuses(on_socket(path)).find("the path exists and is not a socket"),
            std::string::npos);
  EXPECT_EQ(testing::read_file(path), "not a socket\n");
  std::filesystem::remove(path);
  // A stale socket (its daemon died without removing it) is replaced.
  {
    const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
    sockaddr_un sa{};
    sa.sun_family = AF_UNIX;
    std::strncpy(sa.sun_path, path.c_str(), sizeof sa.sun_path - 1);
    ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&sa), sizeof sa), 0);
    ::close(fd);
  }
  IdleDaemon first(on_socket(path));
  // A second daemon on the same path is refused, and the first keeps serving.
  EXPECT_NE(what_refuses(on_socket(path)).find("another daemon is listening on it"),
            std::string::npos);
  ProtocolClient client("unix:" + path);
  EXPECT_EQ(json::parse(client.line())["class"], "VERSION");
}

long resident_kib() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

TEST(DaemonClients, AreLimitedAndCostLittleWhileIdle) {
  testing::TempDir dir;
  auto config = on_socket(dir.file("imutrack.sock"));
  config.max_clients = 300;
  IdleDaemon d(config);
  const long before_kib = resident_kib();
  std::vector<std::unique_ptr<ProtocolClient>> clients;
  for (int k = 0; k < 300; ++k) {
    clients.push_back(std::make_unique<ProtocolClient>(config.listen));
    ASSERT_EQ(json::parse(clients.back()->line())["class"], "VERSION") << "client " << k;
  }
  // 256 KiB each before the output buffers grew on demand: 75 MiB here.
  EXPECT_LT(resident_kib() - before_kib, 20 * 1024);
  ProtocolClient one_more(config.listen);
  const json refusal = json::parse(one_more.line());
  EXPECT_EQ(refusal["class"], "ERROR");
  EXPECT_NE(refusal["message"].get<std::string>().find("too many clients (the limit is 300)"),
            std::string::npos);
  EXPECT_EQ(one_more.line(0.5), "");  // and closed
  clients.back()->send("?DEVICE;\n");
  const json device = json::parse(clients.back()->line());
  EXPECT_EQ(device["clients"], 300);
  EXPECT_EQ(device["refused_clients"], 1);
}

// A burst of connects arriving while the loop is busy waits in the kernel's accept queue. With a
// short queue (16) the rest of the burst is dropped and each client retries its SYN a second
// later; the queue is the kernel's cap, so a burst of 200 all connect at once.
TEST(DaemonClients, ABurstOfConnectsIsQueuedNotDropped) {
  daemon::StreamServer server("127.0.0.1:0", 256, 0660);  // nobody accepts: a busy loop
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_port = htons(static_cast<std::uint16_t>(server.port()));
  sa.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  std::vector<int> fds;
  int connected = 0;
  for (int k = 0; k < 200; ++k) {
    const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    fds.push_back(fd);
    ::connect(fd, reinterpret_cast<sockaddr*>(&sa), sizeof sa);  // completes in the background
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // well short of a SYN retry
  for (const int fd : fds) {
    int error = -1;
    socklen_t len = sizeof error;
    pollfd p{fd, POLLOUT, 0};
    if (::poll(&p, 1, 0) == 1 && ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &error, &len) == 0 &&
        error == 0) {
      ++connected;
    }
    ::close(fd);
  }
  EXPECT_EQ(connected, 200);
}

double cpu_seconds_of(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  std::istringstream fields(text.substr(text.rfind(')') + 2));
  std::string field;
  long ticks = 0;
  for (int k = 3; k <= 15 && fields >> field; ++k) {
    if (k == 14 || k == 15) ticks += std::stol(field);  // utime, stime
  }
  return static_cast<double>(ticks) / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

// Out of descriptors, accept() fails and the listening socket stays readable: the loop must
// pause accepting, not spin, say so once, and accept again when descriptors are free.
TEST(DaemonClients, RunningOutOfDescriptorsNeitherSpinsNorStopsTheDaemon) {
  testing::TempDir dir;
  const std::string socket = "unix:" + dir.file("imutrack.sock");
  const std::string err = dir.file("run.err");
  const std::string script = "ulimit -n 48; exec " + std::string(IMUTRACK_BINARY) +
                             " run --device /dev/imutrack-absent --protocol mip --listen " +
                             socket + " 2>" + err + " & echo $! >" + dir.file("pid") + "; " +
                             testing::shell_wait_for_file(dir.file("imutrack.sock"));
  ASSERT_EQ(testing::run_command(script).exit_code, 0);
  testing::ScopedProcess daemon(std::stoi(testing::read_file(dir.file("pid"))));
  std::vector<std::unique_ptr<ProtocolClient>> clients;
  for (int k = 0; k < 60; ++k) clients.push_back(std::make_unique<ProtocolClient>(socket));
  testing::run_command(testing::shell_wait_for_text(err, "cannot accept clients"));
  // A spinning loop would take the whole of the next second.
  const double cpu_start_s = cpu_seconds_of(daemon.pid());
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const double cpu_s = cpu_seconds_of(daemon.pid()) - cpu_start_s;
  EXPECT_LT(cpu_s, 0.25);
  clients.clear();
  ProtocolClient after(socket);
  EXPECT_EQ(json::parse(after.line(3.0))["class"], "VERSION");
  EXPECT_EQ(daemon.stop(), 0);
  const std::string log = testing::read_file(err);
  EXPECT_NE(log.find("cannot accept clients: Too many open files"), std::string::npos) << log;
}

// Two readers of one port would each get part of the bytes: the second daemon is refused at
// start, with the holder named, and the first keeps its device.
TEST(DaemonDevice, ASecondDaemonOnAHeldDeviceExitsNamingTheHolder) {
  testing::TempDir dir;
  std::string log = "t_s,gx,gy,gz\n";
  for (int k = 0; k < 200; ++k) log += std::to_string(k * 0.01) + ",0.1,0,0\n";
  dir.write("log.csv", log);
  const std::string bin = IMUTRACK_BINARY, link = dir.file("imu");
  const std::string start = bin + " emulate --protocol mip --loop --from " + dir.file("log.csv") +
                            " --link " + link + " >/dev/null 2>&1 & echo $! >" +
                            dir.file("emulator.pid") + "; " + testing::shell_wait_for_file(link) +
                            bin + " run --device " + link +
                            " --protocol mip --listen unix:" + dir.file("first.sock") + " 2>" +
                            dir.file("first.err") + " & echo $! >" + dir.file("first.pid") + "; " +
                            testing::shell_wait_for_file(dir.file("first.sock"));
  ASSERT_EQ(testing::run_command(start).exit_code, 0);
  testing::ScopedProcess emulator(std::stoi(testing::read_file(dir.file("emulator.pid"))));
  testing::ScopedProcess first(std::stoi(testing::read_file(dir.file("first.pid"))));
  const auto second = testing::run_imutrack(
      "run --device " + link + " --protocol mip --listen unix:" + dir.file("second.sock"));
  const pid_t first_pid = first.pid();
  EXPECT_EQ(second.exit_code, 1) << second.err;
  // (The emulator holds its end of the pty too, so it is named as well.)
  EXPECT_NE(second.err.find(link + ": in use by another program (held by "), std::string::npos)
      << second.err;
  EXPECT_NE(second.err.find("pid " + std::to_string(first_pid) + " (imutrack)"), std::string::npos)
      << second.err;
  // The first still reads its device.
  ProtocolClient client("unix:" + dir.file("first.sock"));
  client.line();
  client.send("?DEVICE;\n");
  EXPECT_EQ(json::parse(client.line())["connected"], true);
  EXPECT_EQ(first.stop(), 0);
}

}  // namespace
}  // namespace imutrack
