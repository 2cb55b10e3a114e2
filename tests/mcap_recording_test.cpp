// `run --record X.mcap`: the daemon records its readings and estimates as ROS 2 messages in an
// MCAP file, complete (summary, footer, every CRC) once it stops, that replay reads again; a
// daemon killed leaves its chunks so far, which replay reads too.
#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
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

// An emulated MIP IMU playing 4 s of readings in a loop, and a daemon that reads it, serves its
// estimates on socket and records them to record.
struct RecordingDaemon {
  explicit RecordingDaemon(const std::string& record_name)
      : socket(dir.file("imu.sock")),
        record(dir.file(record_name)),
        emulator(start_emulator()),
        daemon(testing::start_imutrack({"run", "--device", dir.file("imu"), "--protocol", "mip",
                                        "--listen", "unix:" + socket, "--record", record})) {}

  pid_t start_emulator() const {
    std::string play = "t_s,gx,gy,gz,ax,ay,az,mx,my,mz\n";
    for (int k = 0; k < 400; ++k) {
      play += std::to_string(k * 0.01) + ",0.1,0,0.02,0,0.3,9.81,20,0,-40\n";
    }
    dir.write("play.csv", play);
    return testing::start_imutrack({"emulate", "--protocol", "mip", "--loop", "--from",
                                    dir.file("play.csv"), "--link", dir.file("imu")});
  }

  testing::TempDir dir;
  std::string socket, record;
  testing::ScopedProcess emulator, daemon;
};

TEST(McapRecording, TheDaemonRecordsReadingsAndEstimatesThatReplayReadsAgain) {
  RecordingDaemon rig("recorded.mcap");
  const std::string& socket = rig.socket;
  const std::string& record = rig.record;
  {
    daemon::ProtocolClient client("unix:" + socket, 0, 10.0);  // waits for the daemon to listen
    client.send("?WATCH={\"enable\":true};\n");
    for (int k = 0; k < 50; ++k) ASSERT_TRUE(client.wait_for("ATT", 10.0)) << "estimate " << k;
  }
  EXPECT_EQ(rig.daemon.stop(), 0);
  rig.emulator.stop();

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

TEST(McapRecording, ARecordingCutOffByAKillIsReadUpToItsLastChunk) {
  RecordingDaemon rig("killed.mcap");
  const std::string& socket = rig.socket;
  const std::string& record = rig.record;
  {
    // The header, schemas and channels are written at the start; the daemon flushes a chunk at
    // least once a second: estimates come until the file has grown by one.
    daemon::ProtocolClient client("unix:" + socket, 0, 10.0);
    client.send("?WATCH={\"enable\":true};\n");
    ASSERT_TRUE(client.wait_for("ATT", 10.0));
    const auto size = [&] {
      std::error_code error;
      const std::uintmax_t bytes = std::filesystem::file_size(record, error);
      return error ? 0 : bytes;
    };
    const std::uintmax_t at_start = size();
    for (int estimates = 0; size() <= at_start + 1000; ++estimates) {
      ASSERT_LT(estimates, 3000) << "no chunk written";
      ASSERT_TRUE(client.wait_for("ATT", 10.0)) << "estimate " << estimates;
    }
  }
  ::kill(rig.daemon.pid(), SIGKILL);
  rig.daemon.stop();  // reaps it
  rig.emulator.stop();

  const auto replayed = testing::run_imutrack("replay " + record + " --topic /imu/data");
  ASSERT_EQ(replayed.exit_code, 0) << replayed.err;
  EXPECT_NE(replayed.err.find("warning: " + record + ": byte "), std::string::npos) << replayed.err;
  EXPECT_NE(replayed.err.find("before the footer its writer writes last, as where the writer was "
                              "cut off: read up to "),
            std::string::npos)
      << replayed.err;
  long samples = 0;
  const auto at = replayed.out.find("replayed ");
  ASSERT_NE(at, std::string::npos) << replayed.out;
  std::sscanf(replayed.out.c_str() + at, "replayed %ld samples", &samples);
  EXPECT_GE(samples, 10) << replayed.out;
}

}  // namespace
}  // namespace imutrack
