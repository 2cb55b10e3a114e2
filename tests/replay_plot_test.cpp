// replay --svg: a valid SVG document with the series, flags and score it claims, in fixed memory
// for a log of any length.
#include "imutrack/replay/replay_plot.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include <algorithm>
#include <string>

#include "imutrack/tracker/estimate.hpp"
#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

namespace imutrack {
namespace {

using testing::run_command;
using testing::run_imutrack;
using testing::TempDir;

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// The most points in any polyline of the document.
std::size_t most_points(const std::string& svg) {
  std::size_t most = 0;
  for (std::size_t at = svg.find("<polyline points=\""); at != std::string::npos;
       at = svg.find("<polyline points=\"", at + 1)) {
    const std::size_t end = svg.find('"', at + 18);
    most = std::max(most, count(svg.substr(at + 18, end - at - 18), ","));
  }
  return most;
}

TEST(ReplayPlot, AMillionRowsFitInFixedBucketsAndASpikeIsKept) {
  ReplayPlot plot(ReplayPlot::Kind::error);
  for (int i = 0; i < 1000000; ++i) {
    const double e = i == 654321 ? 40.0 : 1.0;  // one row's error spike
    plot.add(i * 1e-3, {e, 0.5, 0.5, 0, 0, 0}, i > 900000 ? kStatusAtRest : 0u);
  }
  EXPECT_EQ(plot.rows(), 1000000u);
  const std::string svg = plot.svg("spike\nsecond line");
  EXPECT_LE(most_points(svg), 2 * ReplayPlot::kMaxBuckets);
  EXPECT_GT(most_points(svg), ReplayPlot::kMaxBuckets / 2);
  EXPECT_NE(svg.find(">40<"), std::string::npos) << "the y axis reaches the spike";
  EXPECT_EQ(count(svg, "fill=\"#2ca02c\" fill-opacity=\"0.12\""), 1u) << "one rest band";
  EXPECT_NE(svg.find(">second line</text>"), std::string::npos);
}

TEST(ReplayPlot, TheTitleIsEscaped) {
  ReplayPlot plot(ReplayPlot::Kind::attitude);
  plot.add(0, {1, 2, 3, 4, 5, 6}, 0);
  plot.add(1, {1, 2, 3, 4, 5, 6}, 0);
  const std::string svg = plot.svg("a<b & \"c\"");
  EXPECT_NE(svg.find("a&lt;b &amp; &quot;c&quot;"), std::string::npos);
  EXPECT_EQ(count(svg, "<polyline"), 6u);  // roll, pitch, yaw; bias x, y, z
}

// The y coordinates of a polyline, in order.
std::vector<double> polyline_ys(const std::string& svg, const std::string& series) {
  const std::size_t end = svg.find("<title>" + series + "</title>");
  const std::size_t at = svg.rfind("<polyline points=\"", end) + 18;
  std::vector<double> ys;
  std::istringstream points(svg.substr(at, svg.find('"', at) - at));
  for (std::string point; points >> point;)
    ys.push_back(std::stod(point.substr(point.find(',') + 1)));
  return ys;
}

// A log with epoch times: the axis counts from its first row, and the title says when that was.
// A yaw turning steadily through ±180° is drawn without a jump. A 6D run names no field flag.
TEST(ReplayPlot, EpochTimesAWrappingYawAndA6dRunReadWell) {
  ReplayPlot plot(ReplayPlot::Kind::attitude);
  plot.set_possible_flags(kStatusAtRest | kStatusAccelRejected);
  for (int i = 0; i <= 6000; ++i) {
    const double t = 1703340000.0 + 0.01 * i, yaw = std::remainder(0.2 * i, 360.0);
    plot.add(t, {0, 0, yaw, 0, 0, 0}, i > 3000 ? kStatusAccelRejected : 0u);
  }
  const std::string svg = plot.svg("turning");
  EXPECT_NE(svg.find(">time from t = 1703340000.000 s, the first sample<"), std::string::npos);
  EXPECT_EQ(count(svg, "17033400"), 1u) << "no tick labelled with the epoch";
  EXPECT_NE(svg.find(">60</text>"), std::string::npos) << "the last tick: 60 s after the first";
  EXPECT_NE(svg.find("time since the first sample (s)"), std::string::npos);
  const std::vector<double> ys = polyline_ys(svg, "yaw");
  ASSERT_GT(ys.size(), 100u);
  double largest_step = 0;
  for (std::size_t k = 1; k < ys.size(); ++k)
    largest_step = std::max(largest_step, std::abs(ys[k] - ys[k - 1]));
  EXPECT_LT(largest_step, 5.0) << "pixels between neighbouring points: no jump across the panel";
  EXPECT_EQ(svg.find("mag rejected"), std::string::npos);
  EXPECT_NE(svg.find("accel rejected"), std::string::npos);
}

// The document parsed by Python's XML parser: the root, its polylines and the title's text.
std::string parsed(const std::string& path) {
  const auto r = run_command(
      "/usr/bin/python3 -c 'import sys, xml.etree.ElementTree as E; n = \"{http://www.w3.org/2000/"
      "svg}\"; root = E.parse(sys.argv[1]).getroot(); print(root.tag == n + \"svg\", "
      "len(root.findall(n + \"polyline\")), root.findall(n + \"text\")[1].text)' " +
      path);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return r.out;
}

TEST(ReplayPlotCli, TheErrorAgainstTruthAndTheAttitudeWithoutAreValidSvg) {
  TempDir dir;
  const std::string base =
      std::string(IMUTRACK_SOURCE_DIR) + "/recordings/broad/07_undisturbed_fast_rotation_B";
  const auto error_svg = dir.file("error.svg");
  const auto r = run_imutrack("replay " + base + ".csv.gz --mode 9d --truth " + base +
                              "_truth.csv.gz --segments " + base + "_movement_segments.csv --svg " +
                              error_svg);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(parsed(error_svg),
            "True 3 RMS error total 1.690 deg, heading 1.333 deg, inclination 1.039 deg over "
            "33617 rows\n");
  // 9d on this trial rejects the field at times (the report says 5.2% of the rows): shaded.
  EXPECT_GT(count(testing::read_file(error_svg), "fill=\"#9467bd\" fill-opacity=\"0.12\""), 0u);

  const auto attitude_svg = dir.file("attitude.svg");
  const auto a = run_imutrack("replay " + base + ".csv.gz --svg " + attitude_svg);
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_EQ(parsed(attitude_svg), "True 6 orientation and gyro bias\n");

  // Never over an input, never the -o file.
  const auto over = run_imutrack("replay " + base + ".csv.gz --svg " + base + ".csv.gz");
  EXPECT_EQ(over.exit_code, 2);
  const auto same =
      run_imutrack("replay " + base + ".csv.gz -o " + error_svg + " --svg " + error_svg);
  EXPECT_EQ(same.exit_code, 2);
}

}  // namespace
}  // namespace imutrack
