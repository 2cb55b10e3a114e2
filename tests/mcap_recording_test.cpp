// `run --record X.mcap`: the daemon records its readings and estimates as ROS 2 messages in an
// MCAP file, complete (summary, footer, every CRC) once it stops, that replay reads again.
#include <gtest/gtest.h>

#include <string>

#include "imutrack/daemon/protocol_client.hpp"
#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

namespace imutrack {
namespace {

// The count column of a topic's row in `imutrack topics`' table.
long messages_of(const std::string& table, const std::string& topic) {
  const auto at = table.find("\n" + topic + " ");
  if (at == std::string::npos) return -1;
  char type[128], encoding[16];
  long count = -1;
  std::sscanf(table.c_str() + at + 1 + topic.size(), "%127s %15s %ld", type, encoding, &count);
  return count;
}

TEST(McapRecording, TheDaemonRecordsReadingsAndEstimatesThatReplayReadsAgain) {
  testing::TempDir dir;
  std::string play = "t_s,gx,gy,gz,ax,ay,az,mx,my,mz\n";
  for (int k = 0; k < 400; ++k) {
    play += std::to_string(k * 0.01) + ",0.1,0,0.02,0,0.3,9.81,20,0,-40\n";
  }
  dir.write("play.csv", play);
  const std::string link = dir.file("imu"), socket = dir.file("imu.sock"),
                    record = dir.file("recorded.mcap");
  testing::ScopedProcess emulator(testing::start_imutrack(
      {"emulate", "--protocol", "mip", "--loop", "--from", dir.file("play.csv"), "--link", link}));
  testing::ScopedProcess daemon(
      testing::start_imutrack({"run", "--device", link, "--protocol", "mip", "--listen",
                               "unix:" + socket, "--record", record}));
  {
    daemon::ProtocolClient client("unix:" + socket, 0, 10.0);  // waits for the daemon to listen
    client.send("?WATCH={\"enable\":true};\n");
    for (int k = 0; k < 50; ++k) ASSERT_TRUE(client.wait_for("ATT", 10.0)) << "estimate " << k;
  }
  EXPECT_EQ(daemon.stop(), 0);
  emulator.stop();

  const auto topics = testing::run_imutrack("topics " + record);  // reads it whole, CRCs too
  ASSERT_EQ(topics.exit_code, 0) << topics.err;
  const long readings = messages_of(topics.out, "/imu/data");
  EXPECT_GE(readings, 50) << topics.out;
  EXPECT_EQ(messages_of(topics.out, "/imu/mag"), readings) << topics.out;
  EXPECT_EQ(messages_of(topics.out, "/imutrack/orientation"), readings) << topics.out;
  EXPECT_EQ(messages_of(topics.out, "/imutrack/imu"), readings) << topics.out;

  const auto replayed = testing::run_imutrack("replay " + record + " --topic /imu/data");
  ASSERT_EQ(replayed.exit_code, 0) << replayed.err;
  EXPECT_NE(replayed.out.find("replayed " + std::to_string(readings) + " samples"),
            std::string::npos)
      << replayed.out;
  EXPECT_NE(replayed.out.find("mode: 9d"), std::string::npos) << replayed.out;
}

}  // namespace
}  // namespace imutrack
