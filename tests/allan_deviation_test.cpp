// Allan deviation against the closed forms of white noise and of a random walk.
#include "imutrack/calibration/allan_deviation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <random>

namespace imutrack {
namespace {

TEST(AllanDeviation, WhiteNoiseFallsAsOneOverRootTauAndGivesItsDensity) {
  const double tau0 = 0.01, sigma = 0.002;  // 100 Hz, rad/s per sample
  std::mt19937 rng(1);
  std::normal_distribution<double> white(0.3, sigma);  // with a bias: it must not matter
  std::vector<double> rate(1'000'000);
  for (auto& x : rate) x = white(rng);
  const auto m = log_spaced_cluster_sizes(rate.size());
  const AllanCurve c = overlapping_allan_deviation(rate, tau0, m);
  ASSERT_GT(c.tau_s.size(), 40u);
  // σ(τ) = σ √(τ0 / τ) for white rate noise.
  for (std::size_t i = 0; i < c.tau_s.size(); ++i) {
    if (c.tau_s[i] > 100.0) break;  // few independent clusters beyond: wide confidence
    EXPECT_NEAR(c.adev[i] / (sigma * std::sqrt(tau0 / c.tau_s[i])), 1.0, 0.05) << c.tau_s[i];
  }
  const NoiseParameters p = fit_noise_parameters(c);
  EXPECT_NEAR(p.angle_random_walk / (sigma * std::sqrt(tau0)), 1.0, 0.02);
  EXPECT_TRUE(std::isnan(p.rate_random_walk));
}

TEST(AllanDeviation, RandomWalkRisesAsRootTauOverThreeAndGivesItsK) {
  const double tau0 = 0.01, step = 1e-5;  // rate random walk: each sample moves by N(0, step)
  std::mt19937 rng(2);
  std::normal_distribution<double> w(0.0, step);
  std::vector<double> rate(1'000'000);
  double x = 0.0;
  for (auto& r : rate) r = (x += w(rng));
  const auto m = log_spaced_cluster_sizes(rate.size());
  const AllanCurve c = overlapping_allan_deviation(rate, tau0, m);
  const double k = step / std::sqrt(tau0);  // K, unit/s/√Hz
  for (std::size_t i = 0; i < c.tau_s.size(); ++i) {
    if (c.tau_s[i] < 1.0 || c.tau_s[i] > 100.0) continue;
    EXPECT_NEAR(c.adev[i] / (k * std::sqrt(c.tau_s[i] / 3.0)), 1.0, 0.15) << c.tau_s[i];
  }
  const NoiseParameters p = fit_noise_parameters(c);
  EXPECT_NEAR(p.rate_random_walk / k, 1.0, 0.15);
}

TEST(AllanDeviation, ClusterSizesAreLogSpacedAndBounded) {
  const auto m = log_spaced_cluster_sizes(1001, 10);
  ASSERT_FALSE(m.empty());
  EXPECT_EQ(m.front(), 1u);
  EXPECT_LE(m.back(), 500u);
  for (std::size_t i = 1; i < m.size(); ++i) EXPECT_GT(m[i], m[i - 1]);
  EXPECT_TRUE(log_spaced_cluster_sizes(2).empty());
}

}  // namespace
}  // namespace imutrack

#include "imutrack/calibration/allan_report.hpp"
#include "imutrack/logs/sample_log_writer.hpp"
#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

namespace imutrack {
namespace {

TEST(AllanCli, WritesTheCurvesThePlotAndKalibrsFields) {
  testing::TempDir dir;
  const auto log = dir.file("rest.csv");
  const double sigma = 0.003;  // rad/s per sample at 200 Hz: N = σ √τ0
  {
    SampleLogWriter w(log, {.accel = true});
    std::mt19937 rng(3);
    std::normal_distribution<double> n(0.0, sigma);
    for (int k = 0; k < 100000; ++k) {
      ImuSample s;
      s.t_s = k / 200.0;
      s.gyro_rad_s = {n(rng), n(rng), n(rng)};
      s.accel_m_s2 = Eigen::Vector3d(n(rng), n(rng), 9.81 + n(rng));
      w.write(s);
    }
    w.close();
  }
  const std::string outputs = " -o " + dir.file("adev.csv") + " --svg " + dir.file("adev.svg") +
                              " --kalibr " + dir.file("imu.yaml");
  // White noise alone shows no random walk: Kalibr's file cannot be whole, and nothing is
  // written unless --partial asks for it.
  const auto whole = testing::run_imutrack("allan " + log + outputs);
  EXPECT_EQ(whole.exit_code, 1);
  EXPECT_NE(whole.err.find("--kalibr: gyroscope_random_walk: no axis's Allan deviation rises"),
            std::string::npos)
      << whole.err;
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 1);  // the log
  const auto r = testing::run_imutrack("allan " + log + outputs + " --partial");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("gyroscope_random_walk is .nan"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("100000 samples at 200 Hz"), std::string::npos) << r.out;
  const std::string csv = testing::read_file(dir.file("adev.csv"));
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "tau_s,gx,gy,gz,ax,ay,az");
  const std::string yaml = testing::read_file(dir.file("imu.yaml"));
  const auto field = [&](const std::string& key) {
    return std::stod(yaml.substr(yaml.find(key + ": ") + key.size() + 2));
  };
  EXPECT_NEAR(field("update_rate"), 200.0, 1e-9);
  EXPECT_NEAR(field("gyroscope_noise_density") / (sigma * std::sqrt(1 / 200.0)), 1.0, 0.05);
  EXPECT_NEAR(field("accelerometer_noise_density") / (sigma * std::sqrt(1 / 200.0)), 1.0, 0.05);
  const std::string svg = testing::read_file(dir.file("adev.svg"));
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("<polyline"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  // Every left-anchored text ends inside the 820 px canvas (at most 7 px a character).
  for (std::size_t at = svg.find("<text x=\""); at != std::string::npos;
       at = svg.find("<text x=\"", at + 1)) {
    const std::size_t open_end = svg.find('>', at), close = svg.find("</text>", at);
    if (svg.substr(at, open_end - at).find("text-anchor") != std::string::npos) continue;
    const double x = std::stod(svg.substr(at + 9));
    const std::string text = svg.substr(open_end + 1, close - open_end - 1);
    EXPECT_LE(x + 7.0 * static_cast<double>(text.size()), 820.0) << text;
  }
  // White noise falls all the way: the lowest point is the last, and B only a bound.
  EXPECT_NE(r.out.find("is an upper bound: the curve still falls at the longest cluster time"),
            std::string::npos)
      << r.out;
  // Readings that never change have no noise to measure: every figure unfitted, and said so.
  const auto constant = dir.write("constant.csv", [] {
    std::string text = "t_s,gx,gy,gz,ax,ay,az\n";
    for (int k = 0; k < 500; ++k) text += std::to_string(k * 0.01) + ",0,0,0,0,0,9.81\n";
    return text;
  }());
  const auto c = testing::run_imutrack("allan " + constant + " --kalibr " + dir.file("c.yaml"));
  EXPECT_EQ(c.exit_code, 1);
  EXPECT_NE(c.err.find("az does not vary"), std::string::npos) << c.err;
  EXPECT_NE(c.err.find("accelerometer_noise_density"), std::string::npos) << c.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("c.yaml")));
  // Too short a log is refused with the reason.
  const auto short_log = dir.write("short.csv", "t_s,gx,gy,gz\n0,0,0,0\n1,0,0,0\n");
  const auto s = testing::run_imutrack("allan " + short_log);
  EXPECT_EQ(s.exit_code, 2);
  EXPECT_NE(s.err.find("needs a long rest"), std::string::npos) << s.err;
}

// Kalibr's file read back by a YAML parser (python3-yaml): every figure a float, `.nan` (not the
// string "nan") for the one white noise cannot show, the topic asked for, and --window keeping
// the rest out of a log that moves afterwards.
TEST(AllanCli, KalibrYamlParsesWithNanAsAFloatTheTopicAndOnlyTheWindow) {
  testing::TempDir dir;
  const auto log = dir.file("rest_then_motion.csv");
  const double sigma = 0.002;  // rad/s per sample at 200 Hz
  {
    SampleLogWriter w(log, {.accel = true});
    std::mt19937 rng(5);
    std::normal_distribution<double> n(0.0, sigma);
    for (int k = 0; k < 60000; ++k) {
      ImuSample s;
      s.t_s = k / 200.0;
      // 200 s at rest, then 100 s of turning that would swamp the noise.
      const double turn = k < 40000 ? 0.0 : 1.5 * std::sin(0.01 * k);
      s.gyro_rad_s = {n(rng) + turn, n(rng), n(rng)};
      s.accel_m_s2 = Eigen::Vector3d(n(rng), n(rng), 9.81 + n(rng));
      w.write(s);
    }
    w.close();
  }
  const auto yaml = dir.file("imu.yaml");
  const auto r = testing::run_imutrack("allan " + log + " --window 0:199.99 --rostopic /rig/imu " +
                                       "--kalibr " + yaml);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("39999 samples at 200 Hz"), std::string::npos) << r.out;
  const auto check = testing::run_command(
      "python3 -c 'import math, sys, yaml\n"
      "d = yaml.safe_load(open(sys.argv[1]))\n"
      "assert d[\"rostopic\"] == \"/rig/imu\", d\n"
      "for k in (\"update_rate\", \"gyroscope_noise_density\", \"gyroscope_random_walk\",\n"
      "          \"accelerometer_noise_density\", \"accelerometer_random_walk\"):\n"
      "    assert isinstance(d[k], float), (k, d[k])\n"
      "print(d[\"gyroscope_noise_density\"] / (" +
      std::to_string(sigma) + " * math.sqrt(1 / 200.0)))' " + yaml);
  ASSERT_EQ(check.exit_code, 0) << check.err;
  EXPECT_NEAR(std::stod(check.out), 1.0, 0.05) << "the window's noise, not the motion's";
  const auto empty = testing::run_imutrack("allan " + log + " --window 400:500");
  EXPECT_EQ(empty.exit_code, 2);
  EXPECT_NE(empty.err.find("0 samples in 400:500 s"), std::string::npos) << empty.err;
}

// A figure no axis lets fit is YAML's .nan, which a YAML parser reads as a float NaN (a bare
// "nan" is a string to it), and is named so the command can say why.
TEST(AllanKalibr, AnUnfittedFigureIsYamlsNanAndNamed) {
  RestLogAllan allan;
  allan.tau0_s = 0.01;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const char* name : {"gx", "gy", "gz", "ax", "ay", "az"}) {
    allan.axes.push_back({name,
                          {},
                          {.angle_random_walk = 1e-4,
                           .bias_instability = 1e-5,
                           .rate_random_walk = nan,
                           .tau_at_minimum_s = 10}});
  }
  allan.axes[1].noise.rate_random_walk = 3e-6;  // one gyro axis fits: the gyro's figure is it
  const KalibrNoiseModel model = kalibr_imu_yaml(allan, "rest.csv", "/imu1");
  EXPECT_EQ(model.unfitted, std::vector<std::string>{"accelerometer_random_walk"});
  testing::TempDir dir;
  const auto file = dir.write("imu.yaml", model.yaml);
  const auto check = testing::run_command(
      "python3 -c 'import math, sys, yaml\n"
      "d = yaml.safe_load(open(sys.argv[1]))\n"
      "assert d[\"rostopic\"] == \"/imu1\" and d[\"update_rate\"] == 100.0, d\n"
      "assert isinstance(d[\"accelerometer_random_walk\"], float), d\n"
      "assert math.isnan(d[\"accelerometer_random_walk\"]), d\n"
      "assert d[\"gyroscope_random_walk\"] == 3e-6, d' " +
      file);
  EXPECT_EQ(check.exit_code, 0) << check.err << model.yaml;
}

TEST(AllanCli, RefusesACorruptedSampleAndWritesNothing) {
  // One NaN would give NaN noise figures, one huge value absurd ones: both are refused.
  for (const char* bad : {"nan", "1e200"}) {
    testing::TempDir dir;
    std::string text = "t_s,gx,gy,gz\n";
    for (int k = 0; k < 1000; ++k) {
      text += std::to_string(k * 0.01) + "," +
              (k == 500 ? bad : std::to_string(1e-3 * std::sin(k))) + ",0,0\n";
    }
    const auto yaml = dir.file("imu.yaml");
    const auto r =
        testing::run_imutrack("allan " + dir.write("rest.csv", text) + " --kalibr " + yaml);
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_NE(r.err.find("sample 501 (t = 5 s)"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(yaml)) << bad;
  }
}

}  // namespace
}  // namespace imutrack
