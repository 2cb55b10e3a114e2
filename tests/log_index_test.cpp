// read_log_index: the topics and counts an MCAP file's summary or a bag's index section says it
// holds, the same as a count of its messages; and none for a file whose summary is missing or not
// what its writer wrote, so that the messages are counted instead. The bags are Debian's
// rosbag's, the MCAP files imutrack's own writer's and tests/bags/make_robotics_logs.py's.
#include "imutrack/bags/log_index.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <string>

#include "imutrack/bags/mcap_estimate_writer.hpp"
#include "imutrack/bags/mcap_records.hpp"
#include "imutrack/logs/output_file.hpp"
#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

namespace imutrack::bags {
namespace {

std::string contents(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

std::string write_estimates(testing::TempDir& dir, int n) {
  const std::string path = dir.file("estimates.mcap");
  McapEstimateWriter writer(OutputFile(path, OutputMode::replace), 1'700'000'000'000'000'000,
                            McapEstimateWriter::Readings::written);
  for (int k = 0; k < n; ++k) {
    ImuSample s;
    s.t_s = k * 1e-3;
    s.gyro_rad_s = {0.1, 0.2, 0.3};
    s.accel_m_s2 = Eigen::Vector3d(0, 0, 9.81);
    if (k % 2 == 0) s.mag_uT = Eigen::Vector3d(20, 0, -40);
    Estimate e;
    e.t_s = s.t_s;
    writer.write_reading(s);
    writer.write(e);
  }
  writer.close();
  return path;
}

// The footer's summary_start field, 8 + 20 + 9 bytes before the end (its record, then the magic).
std::size_t summary_start_field(const std::string& file) {
  return file.size() - mcap::kMagic.size() - 20;
}

void expect_counts_equal(const LogContents& index, const LogContents& counted) {
  ASSERT_EQ(index.topics.size(), counted.topics.size()) << counted.path;
  for (std::size_t i = 0; i < counted.topics.size(); ++i) {
    EXPECT_EQ(index.topics[i].info.name, counted.topics[i].info.name);
    EXPECT_EQ(index.topics[i].info.type, counted.topics[i].info.type);
    EXPECT_EQ(index.topics[i].kind, counted.topics[i].kind);
    if (index.counted) {
      EXPECT_EQ(index.topics[i].count, counted.topics[i].count) << counted.topics[i].info.name;
    }
  }
}

TEST(LogIndex, AnMcapSummaryCountsWhatItsMessagesDo) {
  testing::TempDir dir;
  const std::string path = write_estimates(dir, 3000);
  const std::optional<LogContents> index = read_log_index(path);
  ASSERT_TRUE(index.has_value());
  EXPECT_TRUE(index->counted);
  const LogContents counted = read_log_contents(path);
  expect_counts_equal(*index, counted);
  EXPECT_EQ(counted.topics.at(3).count, 1500u);  // /imu/mag: every other sample
}

TEST(LogIndex, BagsAndMcapFilesWrittenByOthersAgreeWithTheirCounts) {
  testing::TempDir dir;
  const auto made = testing::run_command(
      "/usr/bin/python3 " + std::string(IMUTRACK_SOURCE_DIR) +
      "/tests/bags/make_robotics_logs.py " + IMUTRACK_SOURCE_DIR +
      "/recordings/broad/07_undisturbed_fast_rotation_B.csv.gz 300 " + dir.path().string());
  ASSERT_EQ(made.exit_code, 0) << made.err;
  for (const char* name : {"log_none.bag", "log_lz4.bag", "log_zstd_chunkcrc.mcap"}) {
    const std::optional<LogContents> index = read_log_index(dir.file(name));
    ASSERT_TRUE(index.has_value()) << name;
    EXPECT_TRUE(index->counted) << name;
    expect_counts_equal(*index, read_log_contents(dir.file(name)));
    EXPECT_EQ(index->topics.at(0).count, 300u) << name;
  }
  // A summary without statistics: the topics, their counts not known.
  const std::optional<LogContents> uncounted = read_log_index(dir.file("log_zstd.mcap"));
  ASSERT_TRUE(uncounted.has_value());
  EXPECT_FALSE(uncounted->counted);
  expect_counts_equal(*uncounted, read_log_contents(dir.file("log_zstd.mcap")));
  EXPECT_FALSE(read_log_index(dir.file("log_zstd_nosummary.mcap")).has_value());
  EXPECT_FALSE(read_log_index(dir.file("log.csv")).has_value());
}

TEST(LogIndex, NoSummaryOrOneNotAsWrittenIsNoIndex) {
  testing::TempDir dir;
  const std::string file = contents(write_estimates(dir, 100));
  std::string without = file;
  std::fill_n(without.begin() + static_cast<std::ptrdiff_t>(summary_start_field(file)), 8, '\0');
  EXPECT_FALSE(read_log_index(dir.write("without.mcap", without)).has_value());
  // A byte of the summary changed: its CRC no longer matches.
  std::uint64_t summary_start;
  std::memcpy(&summary_start, file.data() + summary_start_field(file), 8);
  std::string changed = file;
  changed[summary_start + 12] ^= 0x20;
  EXPECT_FALSE(read_log_index(dir.write("changed.mcap", changed)).has_value());
  EXPECT_FALSE(read_log_index(dir.write("cut.mcap", file.substr(0, file.size() / 2))).has_value());
  EXPECT_TRUE(read_log_index(dir.write("whole.mcap", file)).has_value());
}

}  // namespace
}  // namespace imutrack::bags
