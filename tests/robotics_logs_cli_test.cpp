// ROS 1 bags and MCAP files end to end: the same 3,000 samples of BROAD trial 07 written as a
// CSV, as bags by Debian's python3-rosbag (stored, bz2, lz4) and as ROS 2 MCAP files packed by
// the specification in Python (stored, zstd, lz4; with and without a summary). tests/bags/
// make_robotics_logs.py writes them; none of imutrack's code does.
#include <gtest/gtest.h>

#include <algorithm>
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
const std::string kMaker = std::string(IMUTRACK_SOURCE_DIR) + "/tests/bags/make_robotics_logs.py";

std::string contents(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

class RoboticsLogs : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    const auto made =
        run_command("/usr/bin/python3 " + kMaker + " " + kTrial + " 3000 " + dir_->path().string());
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
                             "log_lz4_nosummary.mcap"};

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
  EXPECT_NE(contents(file("decoded.csv")).find("# start_utc: 2023-11-14T22:13:20.000000000Z\n"),
            std::string::npos);
  ASSERT_EQ(run_imutrack("replay " + file("decoded.csv") + " -o " + file("d.csv")).exit_code, 0);
  ASSERT_EQ(run_imutrack("replay " + file("log.csv") + " -o " + file("c.csv")).exit_code, 0);
  EXPECT_TRUE(contents(file("d.csv")) == contents(file("c.csv")));
}

TEST_F(RoboticsLogs, TopicsListsTypeCountAndRate) {
  const auto r = run_imutrack("topics " + file("log_bz2.bag"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.substr(0, r.out.find('\n') + 1), file("log_bz2.bag") + ": ROS 1 bag, 3 topics\n");
  EXPECT_NE(r.out.find("/imu/data                sensor_msgs/Imu                  ros1           "
                       "3000    285.714  samples\n"),
            std::string::npos)
      << r.out;
  EXPECT_NE(
      r.out.find("/notes                   std_msgs/String                  ros1              "
                 "1      0.000  -\n"),
      std::string::npos)
      << r.out;
  const auto m = run_imutrack("topics " + file("log_zstd_nosummary.mcap"));
  EXPECT_NE(m.out.find("/imu/mag                 sensor_msgs/msg/MagneticField    cdr            "
                       "3000    285.714  magnetometer\n"),
            std::string::npos)
      << m.out;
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

}  // namespace
}  // namespace imutrack
