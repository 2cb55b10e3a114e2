// `imutrack replay --batch`: a dataset in one command, the same numbers as single replays,
// whatever the number of threads; a bad log is reported without losing the others.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

namespace imutrack {
namespace {

using testing::run_imutrack;
using testing::TempDir;

const std::string kBroad = std::string(IMUTRACK_SOURCE_DIR) + "/recordings/broad";

std::vector<std::string> split(const std::string& line, char separator) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  for (std::string f; std::getline(in, f, separator);) fields.push_back(f);
  if (!line.empty() && line.back() == separator) fields.emplace_back();
  return fields;
}

// The CSV table's rows by log name.
std::map<std::string, std::vector<std::string>> rows_of(const std::string& csv) {
  std::map<std::string, std::vector<std::string>> rows;
  std::stringstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line,
            "name,samples,mode,rows_scored,total_deg,heading_deg,inclination_deg,at_rest_pct,"
            "accel_rejected_pct,mag_rejected_pct,error");
  while (std::getline(in, line)) {
    const auto f = split(line, ',');
    if (!f.empty()) rows[f[0]] = f;
  }
  return rows;
}

TEST(ReplayBatchCli, EveryBundledTrialScoresAsItsSingleReplayOnAnyNumberOfThreads) {
  const auto two = run_imutrack("replay --batch " + kBroad + " --mode 6d -j 2 --table -");
  ASSERT_EQ(two.exit_code, 0) << two.err;
  const auto one = run_imutrack("replay --batch " + kBroad + " --mode 6d -j 1 --table -");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(two.out, one.out);
  EXPECT_NE(two.err.find("| **mean** |"), std::string::npos) << two.err;
  const auto rows = rows_of(two.out);
  ASSERT_EQ(rows.size(), 11u);  // the nine trials, the mean and the total
  std::uint64_t rows_scored = 0;

  double sum_total = 0.0;
  for (const auto& entry : std::filesystem::directory_iterator(kBroad)) {
    const std::string file = entry.path().filename().string();
    if (!file.ends_with(".csv.gz") || file.find("_truth") != std::string::npos) continue;
    const std::string name = file.substr(0, file.size() - 7);
    const std::string base = kBroad + "/" + name;
    const auto single = run_imutrack("replay " + base + ".csv.gz --mode 6d --truth " + base +
                                     "_truth.csv.gz --segments " + base + "_movement_segments.csv");
    ASSERT_EQ(single.exit_code, 0) << single.err;
    ASSERT_TRUE(rows.count(name)) << name;
    const auto& f = rows.at(name);
    const std::string expected =
        "RMS error: total " + f[4] + " deg, heading " + f[5] + " deg, inclination " + f[6] + " deg";
    EXPECT_NE(single.out.find(expected), std::string::npos) << expected << "\n" << single.out;
    EXPECT_NE(single.out.find("scored " + f[3] + " of"), std::string::npos) << single.out;
    EXPECT_NE(single.out.find("at rest " + f[7] + "%, accel rejected " + f[8] + "%"),
              std::string::npos)
        << single.out;
    EXPECT_EQ(f[2], "6d");
    EXPECT_EQ(f[10], "");
    sum_total += std::stod(f[4]);
    rows_scored += std::stoull(f[3]);
  }
  EXPECT_NEAR(std::stod(rows.at("mean")[4]), sum_total / 9.0, 0.0006);
  // The mean row holds means only; the counts are summed in the total row, which says so.
  EXPECT_EQ(rows.at("mean")[3], "");
  EXPECT_EQ(rows.at("total")[3], std::to_string(rows_scored));
  EXPECT_EQ(rows.at("total")[4], "");
  EXPECT_NE(two.err.find("| **total** |  | " + std::to_string(rows_scored) + " |"),
            std::string::npos)
      << two.err;
}

TEST(ReplayBatchCli, ABadLogIsReportedAndTheOthersAreStillScored) {
  TempDir dir;
  const std::string truth = "t_s,qw,qx,qy,qz\n0,1,0,0,0\n0.5,1,0,0,0\n1,1,0,0,0\n";
  dir.write("good.csv", "t_s,gx,gy,gz\n0,0,0,0\n0.5,0,0,0\n1,0,0,0\n");
  dir.write("good_truth.csv", truth);
  dir.write("bad.csv", "t_s,gx,gy,gz\n0,0,0,0\n-1,0,0,0\n");
  dir.write("bad_truth.csv", truth);
  dir.write("untruthed.csv", "t_s,gx,gy,gz\n0,0,0,0\n");  // no truth: not part of the dataset
  const auto table = dir.file("table.csv");
  const auto r = run_imutrack("replay --batch " + dir.path().string() + " --table " + table);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("bad.csv:3: column 1 (t_s): time -1 s is before the previous row"),
            std::string::npos)
      << r.err;
  const auto rows = rows_of(testing::read_file(table));
  ASSERT_EQ(rows.size(), 4u);  // good, bad, mean, total
  EXPECT_EQ(rows.at("good")[4], "0.000");
  EXPECT_NE(rows.at("bad")[10].find("time -1 s is before the previous row"), std::string::npos);
  EXPECT_FALSE(rows.count("untruthed"));
}

TEST(ReplayBatchCli, WhatCannotBeABatchIsAClearError) {
  TempDir dir;
  const auto lone = dir.write("lone.csv", "t_s,gx,gy,gz\n0,0,0,0\n1,0,0,0\n");
  const auto no_truth = run_imutrack("replay --batch " + lone);
  EXPECT_EQ(no_truth.exit_code, 1);
  EXPECT_NE(no_truth.err.find("lone.csv: no NAME_truth.csv[.gz] beside this log"),
            std::string::npos)
      << no_truth.err;
  std::filesystem::create_directory(dir.path() / "empty");
  const auto empty = run_imutrack("replay --batch " + (dir.path() / "empty").string());
  EXPECT_EQ(empty.exit_code, 2);
  EXPECT_NE(empty.err.find("no sample log with its truth"), std::string::npos) << empty.err;
  const auto with_output = run_imutrack("replay --batch " + kBroad + " -o " + dir.file("o.csv"));
  EXPECT_EQ(with_output.exit_code, 2);
  EXPECT_NE(with_output.err.find("no -o, --at, --truth"), std::string::npos) << with_output.err;
  const auto jobs_alone = run_imutrack("replay " + lone + " -j 2");
  EXPECT_EQ(jobs_alone.exit_code, 2);
  EXPECT_NE(jobs_alone.err.find("-j and --table go with --batch"), std::string::npos);
}

}  // namespace
}  // namespace imutrack
