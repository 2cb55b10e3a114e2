// `imutrack watch`: the terminal client shows the demo's live orientation and device, passes the
// JSON through, and follows the daemon through a restart.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

namespace imutrack {
namespace {

using testing::run_command;
using testing::TempDir;

const std::string kImutrack = IMUTRACK_BINARY;

// Shell text that starts `imutrack demo` on a Unix socket in the background (its pid in $demo).
std::string start_demo(const std::string& socket, double seconds, const std::string& log) {
  return kImutrack + " demo --seconds " + std::to_string(seconds) + " --listen unix:" + socket +
         " >" + log + " 2>&1 & demo=$!; ";
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(WatchCli, ShowsTheDemosOrientationFlagsAndDevice) {
  TempDir dir;
  const std::string socket = dir.file("d.sock");
  // The daemon knows its mode only from its first samples: wait until it reports some (a loaded
  // build can take longer than three frames to get them), then watch.
  const std::string until_samples =
      kImutrack + " watch unix:" + socket + " --json --rate 10 | grep -q -m1 '\"samples\":[1-9]'; ";
  const auto r = run_command(start_demo(socket, 3, dir.file("demo.txt")) + until_samples +
                             kImutrack + " watch unix:" + socket +
                             " --count 3 --rate 10; rc=$?; wait $demo; "
                             "exit $rc");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(count(r.out, "imutrack watch unix:" + socket), 3u) << r.out;
  EXPECT_EQ(count(r.out, "\nroll "), 3u) << r.out;
  EXPECT_EQ(count(r.out, "\nstatus  "), 3u) << r.out;
  EXPECT_NE(r.out.find("(mip), connected"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("mode 9d"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("\x1b["), std::string::npos) << "no cursor control off a terminal";
}

TEST(WatchCli, JsonPassesTheDaemonsLinesThrough) {
  TempDir dir;
  const std::string socket = dir.file("d.sock");
  const auto r = run_command(start_demo(socket, 2, dir.file("demo.txt")) + kImutrack +
                             " watch unix:" + socket +
                             " --json --count 4 --rate 10; rc=$?; "
                             "wait $demo; exit $rc");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::stringstream lines(r.out);
  int att = 0, device = 0;
  for (std::string line; std::getline(lines, line);) {
    const nlohmann::json j = nlohmann::json::parse(line);  // every line is one JSON object
    att += j.at("class") == "ATT";
    device += j.at("class") == "DEVICE";
  }
  EXPECT_EQ(att, 4);
  EXPECT_GE(device, 1);
}

TEST(WatchCli, WaitsForTheDaemonAndFollowsItThroughARestart) {
  TempDir dir;
  const std::string socket = dir.file("d.sock");
  // watch first, with nothing listening; the daemon comes once watch has said it cannot connect
  // (not after a fixed sleep: a loaded or sanitized build can take longer than that to start),
  // goes after two seconds (its demo ends), and comes back.
  const std::string watch_txt = dir.file("watch.txt");
  const auto r =
      run_command(kImutrack + " watch unix:" + socket + " --seconds 10 --rate 10 >" + watch_txt +
                  " 2>&1 & watch=$!; " + testing::shell_wait_for_text(watch_txt, "cannot connect") +
                  start_demo(socket, 2, dir.file("demo1.txt")) + "wait $demo; " +
                  testing::shell_wait_for_text(watch_txt, "reconnecting") +
                  start_demo(socket, 2.5, dir.file("demo2.txt")) + "wait $demo; wait $watch");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string watch = testing::read_file(watch_txt);
  const auto waiting = watch.find("cannot connect to the daemon");
  const auto reconnecting = watch.find("reconnecting");
  ASSERT_NE(waiting, std::string::npos) << watch;
  ASSERT_NE(reconnecting, std::string::npos) << watch;
  // Estimates between the first connection and the loss, and again after it.
  EXPECT_NE(watch.find("\nroll ", waiting), std::string::npos) << watch;
  EXPECT_LT(watch.find("\nroll ", waiting), reconnecting) << watch;
  EXPECT_NE(watch.find("\nroll ", reconnecting), std::string::npos) << watch;
}

}  // namespace
}  // namespace imutrack
