// No command may write over a file it reads: the same path, another spelling of it, a symbolic
// link to it. Each is refused before anything is opened, with one line and exit status 2, and the
// input is left as it was.
#include <gtest/gtest.h>
#include <poll.h>
#include <sys/inotify.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <string>
#include <vector>

#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

namespace imutrack {
namespace {

std::string rest_log(int rows = 3000) {
  std::string text = "t_s,gx,gy,gz,ax,ay,az\n";
  for (int k = 0; k < rows; ++k) text += std::to_string(k * 0.01) + ",0.001,0,0,0,0,9.81\n";
  return text;
}

TEST(OutputSafety, NoCommandWritesOverItsInput) {
  testing::TempDir dir;
  const std::string text = rest_log();
  const std::string log = dir.write("log.csv", text);
  const std::string link = dir.file("link.csv");
  std::filesystem::create_symlink(log, link);
  const std::string respelled = dir.file(".") + "/log.csv";
  for (const std::string& output : {log, link, respelled}) {
    std::vector<std::string> commands{
        "replay " + log + " -o " + output, "allan " + log + " -o " + output,
        "allan " + log + " --svg " + output, "allan " + log + " --kalibr " + output,
        "decode " + log + " --protocol ascii -o " + output};
    if (IMUTRACK_WITH_CALIBRATION) {
      commands.push_back("calibrate bias " + log + " -o " + output);
      commands.push_back("calibrate multipos " + log + " -o " + output);
    }
    for (const std::string& command : commands) {
      const auto r = testing::run_imutrack(command);
      EXPECT_EQ(r.exit_code, 2) << command << "\n" << r.err;
      EXPECT_NE(r.err.find(output + " is the input " + log), std::string::npos) << r.err;
      EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;  // one line
      ASSERT_EQ(testing::read_file(log), text) << command;
    }
  }
}

TEST(OutputSafety, ADifferentOutputIsWritten) {
  testing::TempDir dir;
  const std::string log = dir.write("log.csv", rest_log());
  const auto r = testing::run_imutrack("replay " + log + " -o " + dir.file("out.csv"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir.file("out.csv")));
}

// Waits (at most timeout_s) until a file whose name starts with `prefix` is created in `folder`.
bool wait_for_file(const std::string& folder, const std::string& prefix, double timeout_s) {
  const int watch = ::inotify_init1(IN_CLOEXEC);
  ::inotify_add_watch(watch, folder.c_str(), IN_CREATE);
  const auto present = [&] {
    for (const auto& entry : std::filesystem::directory_iterator(folder)) {
      if (entry.path().filename().string().starts_with(prefix)) return true;
    }
    return false;
  };
  bool found = present();
  for (int waited_ms = 0; !found && waited_ms < timeout_s * 1000; waited_ms += 100) {
    pollfd p{watch, POLLIN, 0};
    if (::poll(&p, 1, 100) > 0) {
      char events[4096];
      [[maybe_unused]] const ssize_t n = ::read(watch, events, sizeof events);
    }
    found = present();
  }
  ::close(watch);
  return found;
}

// ^C or a TERM in the middle of a replay: the process ends by the signal, and leaves neither the
// output nor its temporary.
TEST(OutputSafety, ASignalDuringAReplayLeavesNoTemporaryBehind) {
  for (const int signal_number : {SIGINT, SIGTERM}) {
    testing::TempDir dir;
    int feed[2];
    ASSERT_EQ(::pipe(feed), 0);
    const std::string out = dir.file("out.csv");
    const pid_t child = ::fork();
    if (child == 0) {
      ::dup2(feed[0], STDIN_FILENO);
      ::close(feed[1]);
      ::execl(IMUTRACK_BINARY, IMUTRACK_BINARY, "replay", "-", "-o", out.c_str(),
              static_cast<char*>(nullptr));
      ::_exit(127);
    }
    ::close(feed[0]);
    // A log that never ends: more rows than the reader's 1 MiB block holds, and the pipe kept
    // open.
    const std::string rows = rest_log(100000);
    ASSERT_EQ(::write(feed[1], rows.data(), rows.size()), static_cast<ssize_t>(rows.size()));
    ASSERT_TRUE(wait_for_file(dir.path().string(), ".out.csv.tmp-", 10.0));
    ::kill(child, signal_number);
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ::close(feed[1]);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == signal_number) << status;
    EXPECT_TRUE(std::filesystem::is_empty(dir.path())) << "signal " << signal_number;
  }
}

// A replay with no answer (nothing integrated) exits 1 and leaves no output of any kind.
TEST(OutputSafety, AReplayThatIntegratedNothingWritesNoOutput) {
  testing::TempDir dir;
  const std::string log = dir.write("one.csv", "t_s,gx,gy,gz\n0,0,0,0\n");
  for (const std::string format : {"csv", "jsonl", "tum"}) {
    const auto r = testing::run_imutrack("replay " + log + " -o " + dir.file("out") + " --format " +
                                         format + " --svg " + dir.file("out.svg"));
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find("nothing integrated"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir.file("out"))) << format;
    EXPECT_FALSE(std::filesystem::exists(dir.file("out.svg"))) << format;
  }
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 1);  // the log
}

// --rate may not ask for more than ten rows per sample of the log: refused before a disk fills.
TEST(OutputSafety, ARateFarBeyondTheLogsOwnIsRefusedAndWritesNothing) {
  testing::TempDir dir;
  const std::string log = dir.write("log.csv", rest_log());  // 100 Hz
  auto r = testing::run_imutrack("replay " + log + " -o " + dir.file("out.csv") + " --rate 1e9");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("about 100 Hz so far): at most 1000 Hz"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("out.csv")));
  r = testing::run_imutrack("replay " + log + " -o " + dir.file("out.csv") + " --rate 1000");
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

}  // namespace
}  // namespace imutrack
