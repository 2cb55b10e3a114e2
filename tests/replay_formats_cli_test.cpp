// replay's outputs for the next tool: csv with Euler angles, jsonl, TUM (evo), and --rate's
// regular grid; each read back by a parser and held against the plain CSV.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "imutrack/tracker/euler_angles.hpp"
#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

namespace imutrack {
namespace {

using testing::run_imutrack;
using testing::TempDir;

const std::string kLog =
    std::string(IMUTRACK_SOURCE_DIR) + "/recordings/broad/07_undisturbed_fast_rotation_B.csv.gz";

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<double> numbers_of(const std::string& line, char separator) {
  std::vector<double> v;
  std::stringstream in(line);
  for (std::string f; std::getline(in, f, separator);) v.push_back(std::stod(f));
  return v;
}

// The replay's output to stdout with these options.
std::string output(const std::string& options) {
  const auto r = run_imutrack("replay " + kLog + " -o - " + options);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.out;
}

TEST(ReplayFormatsCli, RateWritesTheGridThatTheSameAtFileWouldGive) {
  const std::string gridded = output("--rate 50");
  const auto rows = lines_of(gridded);
  ASSERT_GT(rows.size(), 1000u);
  // Every row on a multiple of 20 ms, one after the other, from the log's start to its end.
  TempDir dir;
  std::string at = "t_s\n";
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const double t = numbers_of(rows[i], ',').at(0);
    EXPECT_NEAR(t, 0.02 * static_cast<double>(i - 1), 1e-9) << rows[i];
    at += rows[i].substr(0, rows[i].find(',')) + "\n";
  }
  EXPECT_EQ(output("--at " + dir.write("grid.csv", at)), gridded);
  // The plain output has every sample: 285.7 Hz, more rows than the grid's.
  EXPECT_GT(lines_of(output("")).size(), 5 * rows.size());
}

TEST(ReplayFormatsCli, EulerAnglesAreTheQuaternionsZyxAnglesInDegrees) {
  const auto rows = lines_of(output("--rate 10 --euler"));
  ASSERT_EQ(rows.at(0), "t_s,qw,qx,qy,qz,wx,wy,wz,bx,by,bz,status,roll_deg,pitch_deg,yaw_deg");
  constexpr double rad = std::numbers::pi / 180.0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto v = numbers_of(rows[i], ',');
    ASSERT_EQ(v.size(), 15u);
    const Eigen::Quaterniond q(v[1], v[2], v[3], v[4]);
    const Eigen::Quaterniond back =
        quaternion_from_euler_zyx(EulerAngles<double>{v[12] * rad, v[13] * rad, v[14] * rad});
    EXPECT_LT(q.angularDistance(back), 1e-6) << rows[i];
  }
}

TEST(ReplayFormatsCli, JsonLinesCarryTheCsvsFieldsAndParse) {
  const auto csv = lines_of(output("--rate 20"));
  const auto jsonl = lines_of(output("--rate 20 --format jsonl --euler"));
  ASSERT_EQ(jsonl.size() + 1, csv.size());  // no header line
  for (std::size_t i = 0; i < jsonl.size(); ++i) {
    const nlohmann::json j = nlohmann::json::parse(jsonl[i]);
    const auto v = numbers_of(csv[i + 1], ',');
    EXPECT_DOUBLE_EQ(j.at("t_s").get<double>(), v[0]);
    for (int k = 0; k < 4; ++k) EXPECT_DOUBLE_EQ(j.at("q").at(k).get<double>(), v[1 + k]);
    for (int k = 0; k < 3; ++k) {
      EXPECT_DOUBLE_EQ(j.at("omega_rad_s").at(k).get<double>(), v[5 + k]);
      EXPECT_DOUBLE_EQ(j.at("bias_rad_s").at(k).get<double>(), v[8 + k]);
    }
    EXPECT_EQ(j.at("status").get<double>(), v[11]);
    EXPECT_TRUE(j.contains("yaw_deg"));
  }
}

TEST(ReplayFormatsCli, TumIsTimePositionAndTheQuaternionScalarLast) {
  const auto csv = lines_of(output(""));
  const auto tum = lines_of(output("--format tum"));
  ASSERT_EQ(tum.size(), csv.size());
  EXPECT_EQ(tum.at(0), "# timestamp tx ty tz qx qy qz qw");
  for (std::size_t i = 1; i < tum.size(); i += 97) {
    const auto t = numbers_of(tum[i], ' ');
    const auto c = numbers_of(csv[i], ',');
    ASSERT_EQ(t.size(), 8u);
    EXPECT_EQ(t[0], c[0]);
    EXPECT_EQ(t[1], 0.0);
    EXPECT_EQ(t[4], c[2]);  // qx
    EXPECT_EQ(t[6], c[4]);  // qz
    EXPECT_EQ(t[7], c[1]);  // qw, last
  }
}

TEST(ReplayFormatsCli, OutputShapesWithoutAnOutputOrThatContradictAreUsageErrors) {
  TempDir dir;
  const auto at = dir.write("at.csv", "t_s\n1\n");
  const std::vector<std::string> cases = {
      "--rate 50",     "--format jsonl", "-o - --format tum --euler", "-o - --rate 50 --at " + at,
      "-o - --rate 0", "-o - --format x"};
  for (const std::string& args : cases) {
    const auto r = run_imutrack("replay " + kLog + " " + args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_EQ(r.out, "") << args;
  }
}

}  // namespace
}  // namespace imutrack
