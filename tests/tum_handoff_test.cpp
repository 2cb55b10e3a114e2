// replay --format tum with --truth-output: the two trajectory files evo compares
// (`evo_ape tum truth.tum out.tum --pose_relation angle_deg`), read back by a TUM reader of the
// test's own that checks what evo expects of them: 8 space-separated numbers a line, the
// quaternion scalar last, times increasing and printed with fixed microseconds. Compared as evo
// does (each truth row with the estimate nearest in time), the angles give replay's own score.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

namespace imutrack {
namespace {

struct TumPose {
  double t_s;
  std::string time_text;
  Eigen::Quaterniond q;  ///< read from the last four columns, x y z w
};

// Reads a TUM file as evo's file_interface does, failing the test on anything it would refuse.
std::vector<TumPose> read_tum(const std::string& path) {
  std::ifstream in(path);
  std::vector<TumPose> poses;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.starts_with("#")) continue;
    std::istringstream fields(line);
    std::vector<std::string> columns;
    for (std::string f; fields >> f;) columns.push_back(f);
    EXPECT_EQ(columns.size(), 8u) << path << ":" << number << ": " << line;
    if (columns.size() != 8) break;
    TumPose p{std::stod(columns[0]), columns[0],
              Eigen::Quaterniond(std::stod(columns[7]), std::stod(columns[4]),
                                 std::stod(columns[5]), std::stod(columns[6]))};
    EXPECT_NEAR(p.q.norm(), 1.0, 1e-6) << path << ":" << number;
    for (int k = 1; k <= 3; ++k) EXPECT_EQ(std::stod(columns[k]), 0.0);
    EXPECT_TRUE(poses.empty() || p.t_s > poses.back().t_s) << path << ":" << number;
    poses.push_back(p);
  }
  return poses;
}

// Digits, a point, then exactly six digits.
bool fixed_microseconds(const std::string& text) {
  const auto point = text.find('.');
  const auto digits = [](const std::string& part) {
    return !part.empty() && part.find_first_not_of("0123456789") == std::string::npos;
  };
  return point != std::string::npos && digits(text.substr(0, point)) &&
         digits(text.substr(point + 1)) && text.size() - point - 1 == 6;
}

double rms_angle_deg_as_evo_associates(const std::vector<TumPose>& truth,
                                       const std::vector<TumPose>& estimates) {
  double sum2 = 0;
  std::size_t n = 0, k = 0;
  for (const TumPose& t : truth) {
    while (k + 1 < estimates.size() &&
           std::abs(estimates[k + 1].t_s - t.t_s) <= std::abs(estimates[k].t_s - t.t_s))
      ++k;
    if (std::abs(estimates[k].t_s - t.t_s) > 0.01) continue;  // evo's default max_diff
    const double angle = t.q.angularDistance(estimates[k].q) * 180 / M_PI;
    sum2 += angle * angle;
    ++n;
  }
  EXPECT_GT(n, truth.size() * 9 / 10);
  return std::sqrt(sum2 / static_cast<double>(n));
}

TEST(TumHandoff, TheOutputAndTheTruthAreWhatEvoReadsAndScoreAsReplayDoes) {
  testing::TempDir dir;
  const std::string t =
      std::string(IMUTRACK_SOURCE_DIR) + "/recordings/broad/02_undisturbed_slow_rotation_B";
  const std::string out = dir.file("out.tum"), truth = dir.file("truth.tum");
  // 6D: the world frame is aligned to the truth's at the first scored row, as the truth file is.
  const auto r = testing::run_imutrack(
      "replay " + t + ".csv.gz --mode 6d --truth " + t + "_truth.csv.gz --segments " + t +
      "_movement_segments.csv --format tum -o " + out + " --truth-output " + truth);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<TumPose> estimates = read_tum(out), truth_rows = read_tum(truth);
  ASSERT_GT(estimates.size(), 50000u);
  ASSERT_GT(truth_rows.size(), 30000u);
  EXPECT_TRUE(fixed_microseconds(estimates[1].time_text)) << estimates[1].time_text;
  EXPECT_TRUE(fixed_microseconds(truth_rows[1].time_text)) << truth_rows[1].time_text;
  const std::string label = "RMS error: total ";
  const auto at = r.out.find(label);
  ASSERT_NE(at, std::string::npos) << r.out;
  const double total_deg = std::stod(r.out.substr(at + label.size()));
  // The estimate nearest in time, not the one interpolated at the truth's time: within 0.02°.
  EXPECT_NEAR(rms_angle_deg_as_evo_associates(truth_rows, estimates), total_deg, 0.02);
}

TEST(TumHandoff, EpochTimesPrintWithFixedMicroseconds) {
  testing::TempDir dir;
  std::string log = "t_s,gx,gy,gz\n";
  for (int k = 0; k < 100; ++k) {
    char row[64];
    std::snprintf(row, sizeof row, "%.3f,0,0,0.1\n", 1703340000.123 + 0.01 * k);
    log += row;
  }
  dir.write("epoch.csv", log);
  const auto r = testing::run_imutrack("replay " + dir.file("epoch.csv") + " --format tum -o " +
                                       dir.file("o"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<TumPose> poses = read_tum(dir.file("o"));
  ASSERT_EQ(poses.size(), 100u);
  EXPECT_EQ(poses[0].time_text, "1703340000.123000");
  EXPECT_EQ(poses[99].time_text, "1703340001.113000");
}

TEST(TumHandoff, TheTruthOutputNeedsATruthAndAFileOfItsOwn) {
  testing::TempDir dir;
  const std::string t =
      std::string(IMUTRACK_SOURCE_DIR) + "/recordings/broad/02_undisturbed_slow_rotation_B";
  const auto alone =
      testing::run_imutrack("replay " + t + ".csv.gz --truth-output " + dir.file("truth.csv"));
  EXPECT_EQ(alone.exit_code, 2);
  EXPECT_NE(alone.err.find("--truth-output: needs --truth or --truth-from-message"),
            std::string::npos)
      << alone.err;
  const auto same =
      testing::run_imutrack("replay " + t + ".csv.gz --truth " + t + "_truth.csv.gz -o " +
                            dir.file("x") + " --truth-output " + dir.file("x"));
  EXPECT_EQ(same.exit_code, 2);
  EXPECT_NE(same.err.find("--truth-output: names the same file as -o"), std::string::npos)
      << same.err;
  // In csv, the truth log's own format: read back as the truth, it scores as the truth it came
  // from (9D: no alignment, every valid row).
  const std::string csv = dir.file("truth.csv");
  const auto first = testing::run_imutrack("replay " + t + ".csv.gz --truth " + t +
                                           "_truth.csv.gz --truth-output " + csv);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const auto again = testing::run_imutrack("replay " + t + ".csv.gz --truth " + csv);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  const auto rms = [](const std::string& out) { return out.substr(out.find("RMS error")); };
  EXPECT_EQ(rms(again.out), rms(first.out));
}

}  // namespace
}  // namespace imutrack
