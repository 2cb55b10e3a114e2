// The daemon's warnings about its stream: each said once, when it becomes worth a user's notice.
#include "imutrack/daemon/stream_health.hpp"

#include <gtest/gtest.h>

#include <string>

#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

namespace imutrack::daemon {
namespace {

TEST(StreamHealth, BytesThatNeverDecodeAreReportedOnceAfterFourSeconds) {
  StreamHealth h;
  h.connected(100.0, {});
  StreamCounts c;
  c.bytes = 5000;
  EXPECT_EQ(h.check(103.0, c, "mip"), "");  // not yet
  const std::string w = h.check(104.2, c, "mip");
  EXPECT_NE(w.find("5000 bytes arrived in 4 s and none decodes as mip"), std::string::npos) << w;
  EXPECT_EQ(h.check(106.5, c, "mip"), "");  // once
  h.connected(200.0, {});                   // a new connection may say it again
  EXPECT_NE(h.check(204.0, c, "mip"), "");
}

TEST(StreamHealth, SkippedBytesAndDroppedSamplesAreReportedPastOnePercent) {
  StreamHealth h;
  TrackerCounters at_start;
  at_start.rejected_time = 7;  // before this connection: not its share
  h.connected(0.0, at_start);
  StreamCounts c;
  c.bytes = 100000;
  c.decoder.frames = 3000;
  c.decoder.bytes_skipped = 900;
  c.samples = 3000;
  c.tracker = at_start;
  c.tracker.rejected_non_finite = 20;
  EXPECT_EQ(h.check(1.0, c, "xsens"), "");  // 0.9% of the bytes, 0.7% of the samples
  c.decoder.bytes_skipped = 1500;
  c.decoder.checksum_errors = 12;
  std::string w = h.check(2.0, c, "xsens");
  EXPECT_NE(w.find("1.5% of the bytes received were skipped (12 checksum errors)"),
            std::string::npos)
      << w;
  c.tracker.rejected_implausible = 15;
  w = h.check(3.0, c, "xsens");
  EXPECT_NE(w.find("1.2% of the samples were refused by the tracker"), std::string::npos) << w;
  EXPECT_EQ(h.check(4.0, c, "xsens"), "");
}

TEST(StreamHealth, AWrongProtocolIsNamedWithinFiveSeconds) {
  testing::TempDir dir;
  std::string log = "t_s,gx,gy,gz,ax,ay,az\n";
  for (int k = 0; k < 1000; ++k) log += std::to_string(k * 0.01) + ",0.1,0,0,0,0,9.8\n";
  dir.write("log.csv", log);
  const std::string bin = IMUTRACK_BINARY, link = dir.file("imu");
  // A WitMotion board, and a daemon told it speaks MIP.
  const std::string script =
      bin + " emulate --protocol witmotion --from " + dir.file("log.csv") + " --link " + link +
      " >/dev/null 2>&1 & E=$!; " + testing::shell_wait_for_file(link) + bin + " run --device " +
      link + " --protocol mip --listen unix:" + dir.file("s.sock") + " 2>" + dir.file("run.err") +
      " & D=$!; " + testing::shell_wait_for_text(dir.file("run.err"), "none decodes as mip", 20) +
      "kill $D $E; wait";
  ASSERT_EQ(testing::run_command(script).exit_code, 0);
  const std::string err = testing::read_file(dir.file("run.err"));
  EXPECT_NE(err.find("none decodes as mip: is the device set to another protocol"),
            std::string::npos)
      << err;
  EXPECT_NE(err.find("The bytes look like witmotion (`imutrack probe " + link), std::string::npos)
      << err;
}

}  // namespace
}  // namespace imutrack::daemon
