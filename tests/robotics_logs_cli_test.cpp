// ROS 1 bags and MCAP files end to end: the same 3,000 samples of BROAD trial 07 written as a
// CSV, as bags by Debian's python3-rosbag (stored, bz2, lz4) and as ROS 2 MCAP files packed by
// the specification in Python (stored, zstd, lz4; with and without a summary; with every CRC and
// with the chunk CRCs alone, as rosbag2's writer leaves them), the IMU messages carrying the
// trial's optical truth as their orientation. tests/bags/make_robotics_logs.py writes them; none
// of imutrack's code does.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>

#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

namespace imutrack {
namespace {

using testing::run_command;
using testing::run_imutrack;
using testing::TempDir;

const std::string kTrial =
    std::string(IMUTRACK_SOURCE_DIR) + "/recordings/broad/07_undisturbed_fast_rotation_B.csv.gz";
const std::string kTruth = std::string(IMUTRACK_SOURCE_DIR) +
                           "/recordings/broad/07_undisturbed_fast_rotation_B_truth.csv.gz";
const std::string kMaker = std::string(IMUTRACK_SOURCE_DIR) + "/tests/bags/make_robotics_logs.py";

std::string contents(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

class RoboticsLogs : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    const auto made = run_command("/usr/bin/python3 " + kMaker + " " + kTrial + " 3000 " +
                                  dir_->path().string() + " --orientation " + kTruth);
    ASSERT_EQ(made.exit_code, 0) << made.err;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string file(const std::string& name) { return dir_->file(name); }
  static TempDir* dir_;
};
TempDir* RoboticsLogs::dir_ = nullptr;

const char* const kLogs[] = {"log_none.bag",
                             "log_bz2.bag",
                             "log_lz4.bag",
                             "log_none.mcap",
                             "log_zstd.mcap",
                             "log_lz4.mcap",
                             "log_none_nosummary.mcap",
                             "log_zstd_nosummary.mcap",
                             "log_lz4_nosummary.mcap",
                             "log_none_chunkcrc.mcap",
                             "log_zstd_chunkcrc.mcap",
                             "log_lz4_chunkcrc.mcap"};

TEST_F(RoboticsLogs, ReplayOfEveryBagAndMcapEqualsReplayOfTheCsvToTheBit) {
  for (const char* mode : {"9d", "6d"}) {
    const std::string csv_out = file(std::string("csv_") + mode + ".csv");
    const auto csv =
        run_imutrack("replay " + file("log.csv") + " --mode " + mode + " -o " + csv_out);
    ASSERT_EQ(csv.exit_code, 0) << csv.err;
    const std::string expected = contents(csv_out);
    ASSERT_GT(expected.size(), 3000u * 100);
    for (const char* log : kLogs) {
      const std::string out = file(std::string(log) + "_" + mode + ".csv");
      const auto r = run_imutrack("replay " + file(log) + " --mode " + mode + " -o " + out);
      ASSERT_EQ(r.exit_code, 0) << log << ": " << r.err;
      EXPECT_TRUE(contents(out) == expected) << log << " in " << mode;
      EXPECT_NE(r.out.find("columns read as: topic /imu/data (sensor_msgs"), std::string::npos)
          << r.out;
      EXPECT_NE(r.out.find("t_s: the header stamps, t = 0 at 2023-11-14T22:13:20.000000000Z"),
                std::string::npos)
          << r.out;
    }
  }
}

// A bag whose recorder never closed it has no index (index_pos 0 in its header): its messages
// are counted first instead, with the same samples.
TEST_F(RoboticsLogs, ABagWithoutItsIndexReplaysTheSame) {
  std::string bag = contents(file("log_lz4.bag"));
  const std::size_t field = bag.find("index_pos=");
  ASSERT_NE(field, std::string::npos);
  std::fill_n(bag.begin() + static_cast<std::ptrdiff_t>(field + 10), 8, '\0');
  const std::string unindexed = dir_->write("unindexed.bag", bag);
  ASSERT_EQ(run_imutrack("replay " + unindexed + " -o " + file("unindexed.csv")).exit_code, 0);
  ASSERT_EQ(run_imutrack("replay " + file("log_lz4.bag") + " -o " + file("indexed.csv")).exit_code,
            0);
  EXPECT_EQ(contents(file("unindexed.csv")), contents(file("indexed.csv")));
}

TEST_F(RoboticsLogs, OfflineReplayOfABagEqualsTheCsvsToo) {
  const auto csv = run_imutrack("replay " + file("log.csv") + " --offline -o " + file("c.csv"));
  const auto bag = run_imutrack("replay " + file("log_lz4.bag") + " --offline -o " + file("b.csv"));
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  ASSERT_EQ(bag.exit_code, 0) << bag.err;
  EXPECT_TRUE(contents(file("c.csv")) == contents(file("b.csv")));
}

// What a command wrote of its input, with the input's name and the time it ran taken out.
std::string without(std::string text, const std::string& name) {
  for (auto at = text.find(name); at != std::string::npos; at = text.find(name)) {
    text.replace(at, name.size(), "LOG");
  }
  const auto time = text.find("\"time\": \"");
  if (time != std::string::npos) text.erase(time, text.find('\n', time) - time);
  return text;
}

TEST_F(RoboticsLogs, CalibrateBiasAndAllanOfABagEqualTheCsvs) {
  const auto csv = run_imutrack("calibrate bias " + file("log.csv") + " -o " + file("c.toml"));
  ASSERT_EQ(csv.exit_code, 0) << csv.err;
  for (const char* log : {"log_bz2.bag", "log_zstd.mcap"}) {
    const auto bag = run_imutrack("calibrate bias " + file(log) + " -o " + file("b.toml"));
    ASSERT_EQ(bag.exit_code, 0) << bag.err;
    EXPECT_EQ(bag.out, csv.out);
    EXPECT_EQ(without(contents(file("b.toml")), file(log)),
              without(contents(file("c.toml")), file("log.csv")));
    const auto allan_csv = run_imutrack("allan " + file("log.csv"));
    const auto allan_bag = run_imutrack("allan " + file(log));
    ASSERT_EQ(allan_bag.exit_code, 0) << allan_bag.err;
    EXPECT_EQ(allan_bag.out, allan_csv.out);
    EXPECT_NE(allan_csv.out.find("3000 samples at 285.714 Hz"), std::string::npos) << allan_csv.out;
  }
}

TEST_F(RoboticsLogs, DecodeWritesTheTopicsAsASampleLogThatReplaysTheSame) {
  const auto r = run_imutrack("decode " + file("log_lz4.mcap") + " -o " + file("decoded.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(contents(file("decoded.csv")).find("# start: 2023-11-14T22:13:20.000000000Z\n"),
            std::string::npos);
  ASSERT_EQ(run_imutrack("replay " + file("decoded.csv") + " -o " + file("d.csv")).exit_code, 0);
  ASSERT_EQ(run_imutrack("replay " + file("log.csv") + " -o " + file("c.csv")).exit_code, 0);
  EXPECT_TRUE(contents(file("d.csv")) == contents(file("c.csv")));
}

// The line of the topics table that starts with the topic's name, its columns one space apart.
std::string row_of(const std::string& table, const std::string& topic) {
  const auto at = table.find("\n" + topic + " ");
  if (at == std::string::npos) return "no row for " + topic;
  std::string row = table.substr(at + 1, table.find('\n', at + 1) - at - 1), single;
  for (const char c : row) {
    if (c != ' ' || single.empty() || single.back() != ' ') single += c;
  }
  return single;
}

TEST_F(RoboticsLogs, TopicsListsTypeCountAndRate) {
  const auto r = run_imutrack("topics " + file("log_bz2.bag"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.substr(0, r.out.find('\n') + 1), file("log_bz2.bag") + ": ROS 1 bag, 3 topics\n");
  EXPECT_EQ(row_of(r.out, "/imu/data"),
            "/imu/data sensor_msgs/Imu ros1 3000 285.714 samples; orientation in 2209");
  EXPECT_EQ(row_of(r.out, "/imu/mag"),
            "/imu/mag sensor_msgs/MagneticField ros1 3000 285.714 magnetometer");
  EXPECT_EQ(row_of(r.out, "/notes"), "/notes std_msgs/String ros1 1 0.000 -");
  const auto m = run_imutrack("topics " + file("log_zstd_nosummary.mcap"));
  EXPECT_EQ(row_of(m.out, "/imu/mag"),
            "/imu/mag sensor_msgs/msg/MagneticField cdr 3000 285.714 magnetometer");
}

// The device's own orientation in its messages is a truth to score against: the same score, to
// the digit, as the same orientations given as a truth log.
TEST_F(RoboticsLogs, TruthFromTheMessagesScoresAsTheTruthLogDoes) {
  for (const std::string mode : {"--mode 9d", "--mode 6d --offline"}) {
    const auto csv =
        run_imutrack("replay " + file("log.csv") + " --truth " + file("truth.csv") + " " + mode);
    ASSERT_EQ(csv.exit_code, 0) << csv.err;
    const std::string score = csv.out.substr(csv.out.find("scored "));
    EXPECT_NE(score.find("scored 2209 of 2209 valid truth rows"), std::string::npos) << score;
    for (const char* log : {"log_none.bag", "log_lz4_nosummary.mcap"}) {
      const auto own = run_imutrack("replay " + file(log) + " --truth-from-message " + mode);
      ASSERT_EQ(own.exit_code, 0) << own.err;
      EXPECT_EQ(own.out.substr(own.out.find("scored ")), score) << log << " " << mode;
    }
  }
  const auto csv = run_imutrack("replay " + file("log.csv") + " --truth-from-message");
  EXPECT_EQ(csv.exit_code, 2);
  EXPECT_EQ(csv.err, "imutrack replay: --truth-from-message: needs a ROS 1 bag or MCAP file: " +
                         file("log.csv") + " has no IMU messages\n");
}

// replay --batch scores every bag and MCAP file of a folder against its own messages.
TEST_F(RoboticsLogs, ABatchScoresEachBagAgainstItsOwnMessages) {
  const auto csv = run_imutrack("replay " + file("log.csv") + " --truth " + file("truth.csv"));
  const auto score = [](const std::string& out) {
    const auto at = out.find("RMS error: total ");
    return out.substr(at + 17, 5);
  };
  const auto batch = run_imutrack("replay --batch " + dir_->path().string() +
                                  " --truth-from-message -j 2 --table " + file("table.csv"));
  ASSERT_EQ(batch.exit_code, 0) << batch.err;
  const std::string table = contents(file("table.csv"));
  for (const char* log : kLogs) {
    const auto at = table.find(std::string("\n") + log + ",3000,9d,2209,");
    ASSERT_NE(at, std::string::npos) << log << "\n" << table;
    EXPECT_NE(table.substr(at, table.find('\n', at + 1) - at).find("," + score(csv.out) + ","),
              std::string::npos)
        << table;
  }
  EXPECT_EQ(table.find("\nlog,"), std::string::npos) << "the CSV has no NAME_truth beside it";
}

// replay --format mcap: the estimates and the readings as ROS 2 messages at the log's UTC start
// plus t. Its readings replay again as the log they came from did, to the bit.
TEST_F(RoboticsLogs, AnMcapReplayWritesReplaysAgain) {
  const std::string out = file("estimates.mcap");
  const auto r =
      run_imutrack("replay " + file("log_lz4.bag") + " --mode 6d --format mcap -o " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto topics = run_imutrack("topics " + out);
  EXPECT_EQ(row_of(topics.out, "/imutrack/orientation"),
            "/imutrack/orientation geometry_msgs/msg/QuaternionStamped cdr 3000 285.714 -");
  EXPECT_EQ(row_of(topics.out, "/imutrack/imu"),
            "/imutrack/imu sensor_msgs/msg/Imu cdr 3000 285.714 samples; orientation in 3000");
  EXPECT_EQ(row_of(topics.out, "/imu/data"),
            "/imu/data sensor_msgs/msg/Imu cdr 3000 285.714 samples");
  const auto again =
      run_imutrack("replay " + out + " --topic /imu/data --mode 6d -o " + file("again.csv"));
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.out.find("t = 0 at 2023-11-14T22:13:20.000000000Z"), std::string::npos)
      << again.out;
  ASSERT_EQ(run_imutrack("replay " + file("log.csv") + " --mode 6d -o " + file("c.csv")).exit_code,
            0);
  EXPECT_TRUE(contents(file("again.csv")) == contents(file("c.csv")));
  // Two Imu topics: which is the samples must be said.
  const auto two = run_imutrack("replay " + out);
  EXPECT_EQ(two.exit_code, 2);
  EXPECT_EQ(two.err, "imutrack replay: --topic: " + out +
                         " has several sensor_msgs/Imu topics (/imutrack/imu, /imu/data): name "
                         "one\n");
}

// --offline: the smoother hands out estimates alone, and the readings are read again from the
// log beside them; a 9d replay of the MCAP file's readings is the CSV's, and its /imu/mag the
// magnetometer's every reading. From standard input, which cannot be read twice, the estimates
// alone.
TEST_F(RoboticsLogs, AnOfflineMcapReplayWritesTheReadingsToo) {
  const std::string out = file("offline.mcap");
  ASSERT_EQ(run_imutrack("replay " + file("log_zstd.mcap") + " --offline --format mcap -o " + out)
                .exit_code,
            0);
  const auto topics = run_imutrack("topics " + out);
  EXPECT_EQ(row_of(topics.out, "/imu/data"),
            "/imu/data sensor_msgs/msg/Imu cdr 3000 285.714 samples");
  EXPECT_EQ(row_of(topics.out, "/imu/mag"),
            "/imu/mag sensor_msgs/msg/MagneticField cdr 3000 285.714 magnetometer");
  ASSERT_EQ(run_imutrack("replay " + out + " --topic /imu/data -o " + file("offline_again.csv"))
                .exit_code,
            0);
  ASSERT_EQ(run_imutrack("replay " + file("log.csv") + " -o " + file("live.csv")).exit_code, 0);
  EXPECT_TRUE(contents(file("offline_again.csv")) == contents(file("live.csv")));

  const std::string piped = file("piped.mcap");
  ASSERT_EQ(run_imutrack("replay - --offline --format mcap -o " + piped + " < " + file("log.csv"))
                .exit_code,
            0);
  const auto piped_topics = run_imutrack("topics " + piped);
  EXPECT_EQ(piped_topics.out.find("/imu/data"), std::string::npos) << piped_topics.out;
  EXPECT_NE(row_of(piped_topics.out, "/imutrack/orientation"), "");
}

TEST_F(RoboticsLogs, ATopicItLacksOrOfAnotherTypeIsOneLine) {
  const auto none = run_imutrack("replay " + file("log_none.bag") + " --topic /nope");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_EQ(none.err, "imutrack replay: --topic: no topic /nope in " + file("log_none.bag") +
                          " (its sensor_msgs/Imu topics: /imu/data)\n");
  const auto other = run_imutrack("allan " + file("log_none.mcap") + " --mag-topic /imu/data");
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_EQ(other.err, "imutrack allan: --mag-topic: /imu/data in " + file("log_none.mcap") +
                           " is sensor_msgs/msg/Imu (cdr), not sensor_msgs/MagneticField\n");
}

TEST_F(RoboticsLogs, ACutFileNamesTheRecordsOffsetAndLeavesTheOutputAsItWas) {
  const std::string bag = contents(file("log_lz4.bag"));
  const std::string cut = dir_->write("cut.bag", bag.substr(0, bag.size() / 2));
  const std::string out = dir_->write("kept.csv", "an earlier output\n");
  const auto r = run_imutrack("replay " + cut + " -o " + out);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err.find("imutrack replay: error: " + cut + ": byte "), 0u) << r.err;
  EXPECT_NE(r.err.find(": the file is cut short in the middle of a record\n"), std::string::npos)
      << r.err;
  EXPECT_EQ(contents(out), "an earlier output\n");
}

// A bag its recorder never closed (index_pos 0), cut off in a chunk: its samples up to that
// chunk are read, with a warning, and their estimates are those of the whole bag's first ones.
TEST_F(RoboticsLogs, ABagCutOffBeforeItWasClosedIsReadUpToItsLastWholeRecord) {
  std::string bag = contents(file("log_lz4.bag"));
  const std::size_t field = bag.find("index_pos=");
  ASSERT_NE(field, std::string::npos);
  std::fill_n(bag.begin() + static_cast<std::ptrdiff_t>(field + 10), 8, '\0');
  const std::string cut = dir_->write("cut_off.bag", bag.substr(0, bag.size() / 2));
  const auto r = run_imutrack("replay " + cut + " -o " + file("cut_off.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: " + cut + ": byte "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(": the bag ends in the middle of this record, and its recorder never "
                       "closed it (no index), as where the recorder was cut off: read up to "
                       "there\n"),
            std::string::npos)
      << r.err;
  ASSERT_EQ(run_imutrack("replay " + file("log_lz4.bag") + " -o " + file("whole.csv")).exit_code,
            0);
  const std::string part = contents(file("cut_off.csv")), whole = contents(file("whole.csv"));
  EXPECT_GT(std::count(part.begin(), part.end(), '\n'), 100);
  EXPECT_LT(part.size(), whole.size());
  EXPECT_EQ(whole.substr(0, part.size()), part);
  // Every command that reads it says so, and goes on.
  const std::string warning = "warning: " + cut + ": byte ";
  for (const std::string& command :
       {"topics " + cut, "decode " + cut + " -o " + file("cut_off_samples.csv"),
        "calibrate bias " + cut + " --force", "allan " + cut}) {
    const auto other = run_imutrack(command);
    EXPECT_EQ(other.exit_code, 0) << command << ": " << other.err;
    EXPECT_NE(other.err.find(warning), std::string::npos) << command << ": " << other.err;
  }
}

// Read in one pass (its summary gives the topics), a file's CRCs are checked as its samples are
// read: a changed byte in a stored chunk is caught at the DataEnd, after every sample was taken,
// and the output that was there stays as it was.
TEST_F(RoboticsLogs, AChangedByteIsCaughtByTheDataSectionsCrcInTheOnePass) {
  std::string mcap = contents(file("log_none.mcap"));
  mcap[mcap.size() / 3] ^= 1;
  const std::string changed = dir_->write("changed.mcap", mcap);
  const std::string out = dir_->write("kept.csv", "an earlier output\n");
  const auto r = run_imutrack("replay " + changed + " -o " + out);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err.find("imutrack replay: error: " + changed + ": byte "), 0u) << r.err;
  EXPECT_NE(r.err.find(" (DataEnd): the data section's CRC is "), std::string::npos) << r.err;
  EXPECT_EQ(contents(out), "an earlier output\n");
}

// The lz4 frames rosbag writes end with the XXH32 checksum of their content, which imutrack
// checks itself (liblz4's own check is told to skip it): a changed checksum is one line.
TEST_F(RoboticsLogs, AnLz4FramesContentChecksumIsChecked) {
  std::string bag = contents(file("log_lz4.bag"));
  const std::size_t frame = bag.find("\x04\x22\x4d\x18");  // LZ4's frame magic, little-endian
  ASSERT_NE(frame, std::string::npos);
  std::uint32_t frame_bytes;  // the chunk record's data: the frame, its length before it
  std::memcpy(&frame_bytes, bag.data() + frame - 4, 4);
  bag[frame + frame_bytes - 1] ^= 0x40;  // the checksum's last byte
  const auto r = run_imutrack("replay " + dir_->write("checksum.bag", bag) + " -o -");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(": chunk: lz4: the frame's content checksum is "), std::string::npos)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(RoboticsLogsStamps, ZeroStampsFallBackToTheReceiveTimesAndSaySo) {
  TempDir dir;
  const auto made = run_command("/usr/bin/python3 " + kMaker + " " + kTrial + " 500 " +
                                dir.path().string() + " --zero-stamps");
  ASSERT_EQ(made.exit_code, 0) << made.err;
  const auto r = run_imutrack("replay " + dir.file("log_lz4.bag") + " -o " + dir.file("o.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("t_s: the recorder's receive times, not the header stamps (/imu/data's "
                       "message 1 has a zero stamp), t = 0 at 2023-11-14T22:13:20.000250000Z"),
            std::string::npos)
      << r.out;
  // The receive times are the stamps 0.25 ms late: the same intervals, so the same samples.
  const std::string rows = contents(dir.file("o.csv"));
  EXPECT_EQ(std::count(rows.begin(), rows.end(), '\n'), 501);
}

// A device clock stepped 1 s back at sample 200: the stamps time the samples up to it, the
// receive times from there, shifted to continue from the last stamp. The receive times are the
// true stamps 0.25 ms late, so the times come out as the true stamps, and the replay as the CSV's.
TEST(RoboticsLogsStamps, AStampBackInTimeSwitchesToTheReceiveTimesWithoutAJump) {
  TempDir dir;
  const auto made = run_command("/usr/bin/python3 " + kMaker + " " + kTrial + " 500 " +
                                dir.path().string() + " --stamps-back-at 200");
  ASSERT_EQ(made.exit_code, 0) << made.err;
  for (const char* bag : {"log_none.bag", "log_lz4.bag"}) {
    const auto r = run_imutrack("replay " + dir.file(bag) + " -o " + dir.file("bag.csv"));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("t_s: the header stamps for /imu/data's first 200 messages, then the "
                         "recorder's receive times, continuing from them (/imu/data's message "
                         "201's stamp goes back in time), t = 0 at 2023-11-14T22:13:20.000000000Z"),
              std::string::npos)
        << r.out;
    ASSERT_EQ(
        run_imutrack("replay " + dir.file("log.csv") + " -o " + dir.file("csv.csv")).exit_code, 0);
    EXPECT_EQ(contents(dir.file("bag.csv")), contents(dir.file("csv.csv"))) << bag;
  }
}

}  // namespace
}  // namespace imutrack
