// Calibration: the gyro bias fit, static intervals, the calibration file, and their use by replay.
#include <gtest/gtest.h>

#include <filesystem>

#include <cmath>
#include <random>

#include "imutrack/calibration/calibration_file.hpp"
#include "imutrack/calibration/gyro_bias_fit.hpp"
#include "imutrack/calibration/static_intervals.hpp"
#include "imutrack/logs/io_error.hpp"
#include "imutrack/logs/sample_log_reader.hpp"
#include "imutrack/replay/replay.hpp"
#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

namespace imutrack {
namespace {

std::vector<ImuSample> rest_with_bumps(const Eigen::Vector3d& bias, double sigma, double rate_hz,
                                       double seconds, int bumps, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, sigma);
  std::vector<ImuSample> out(static_cast<std::size_t>(rate_hz * seconds));
  for (std::size_t k = 0; k < out.size(); ++k) {
    out[k].t_s = static_cast<double>(k) / rate_hz;
    out[k].gyro_rad_s = bias + Eigen::Vector3d(n(rng), n(rng), n(rng));
    out[k].accel_m_s2 = Eigen::Vector3d(0, 0, 9.81);
  }
  // Bumps on the table: 0.2 s of a 0.3 rad/s jolt, all in the same direction.
  for (int b = 0; b < bumps; ++b) {
    const auto start = static_cast<std::size_t>((b + 1) * out.size() / (bumps + 1));
    for (std::size_t k = start; k < start + static_cast<std::size_t>(0.2 * rate_hz); ++k) {
      out[k].gyro_rad_s += Eigen::Vector3d(0.3, 0.3, -0.3);
    }
  }
  return out;
}

TEST(GyroBiasFit, RecoversTheBiasToItsStandardErrorAndIgnoresBumps) {
  const Eigen::Vector3d bias(3.5e-3, 2.1e-3, -4.0e-3);
  const double sigma = 1.7e-3;
  const auto samples = rest_with_bumps(bias, sigma, 285.714, 60.0, 5, 4);
  const GyroBiasFit fit = fit_gyro_bias(samples, 1 / 285.714);
  // The plain mean is pulled off by the bumps: 5 · 0.2 s · 0.3 rad/s over 60 s = 5 mrad/s.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& s : samples) mean += s.gyro_rad_s / static_cast<double>(samples.size());
  EXPECT_GT((mean - bias).norm(), 3e-3);
  for (int k = 0; k < 3; ++k) {
    EXPECT_LT(std::abs(fit.bias_rad_s[k] - bias[k]),
              std::max(0.01 * std::abs(bias[k]), 4 * fit.standard_error_rad_s[k]))
        << k;
    // σ/√n, n the samples: what an ideal estimator achieves.
    EXPECT_NEAR(fit.standard_error_rad_s[k], sigma / std::sqrt(samples.size()),
                0.3 * sigma / std::sqrt(samples.size()));
    EXPECT_NEAR(fit.noise_stddev_rad_s[k], sigma, 0.05 * sigma);
  }
  EXPECT_GE(fit.windows_downweighted, 5u);
  EXPECT_TRUE(fit.warnings.empty()) << fit.warnings.front();
}

TEST(GyroBiasFit, WarnsWhenTheDataIsNotStatic) {
  auto samples = rest_with_bumps(Eigen::Vector3d::Zero(), 1e-3, 200, 20.0, 0, 5);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    samples[k].gyro_rad_s.x() += 0.2 * std::sin(static_cast<double>(k) * 0.01);  // turning
  }
  const GyroBiasFit fit = fit_gyro_bias(samples, 1 / 200.0);
  ASSERT_FALSE(fit.warnings.empty());
  EXPECT_NE(fit.warnings.front().find("not static enough"), std::string::npos)
      << fit.warnings.front();
}

TEST(StaticIntervals, FindTheDocumentedRestPhasesOfTheXioRecording) {
  const std::vector<ImuSample> samples = read_sample_log(
      std::string(IMUTRACK_SOURCE_DIR) + "/recordings/xio_fusion/sensor_data.csv.gz");
  const auto found = detect_static_intervals(samples);
  // recordings/README.md: rest at 0-12.9, 60.3-65.2, 74.0-80.2, 96.3-100.9, 102.0-115.7,
  // 117.3-135.3 s.
  const double rests[][2] = {{0, 12.9},     {60.3, 65.2},   {74.0, 80.2},
                             {96.3, 100.9}, {102.0, 115.7}, {117.3, 135.3}};
  for (const auto& r : rests) {
    double covered = 0;
    for (const auto& f : found)
      covered += std::max(0.0, std::min(f.end_s, r[1]) - std::max(f.begin_s, r[0]));
    EXPECT_GT(covered, 0.6 * (r[1] - r[0])) << r[0] << ".." << r[1];
  }
  // And nothing found in the motion between them.
  for (const auto& f : found) {
    bool inside = false;
    for (const auto& r : rests)
      inside = inside || (f.begin_s >= r[0] - 0.5 && f.end_s <= r[1] + 0.5);
    EXPECT_TRUE(inside) << f.begin_s << ".." << f.end_s;
  }
}

TEST(CalibrationFile, RoundTripsAndRefusesMalformedFiles) {
  testing::TempDir dir;
  Calibration c;
  c.gyro =
      SensorCalibration{Eigen::Vector3d(1e-3, -2e-3, 3e-3), Eigen::Matrix3d::Identity() * 1.01};
  c.gyro->matrix(0, 1) = 0.002;
  c.accel = SensorCalibration{Eigen::Vector3d(0.1, 0.2, -0.3), Eigen::Matrix3d::Identity()};
  c.noise["gyro_noise_density"] = 1e-4;
  c.source_method = "multipos";
  const auto path = dir.file("cal.json");
  write_calibration_file(path, c);
  const Calibration back = read_calibration_file(path);
  EXPECT_EQ(back.gyro->bias, c.gyro->bias);
  EXPECT_EQ(back.gyro->matrix, c.gyro->matrix);
  EXPECT_EQ(back.accel->bias, c.accel->bias);
  EXPECT_EQ(back.noise.at("gyro_noise_density"), 1e-4);
  EXPECT_EQ(back.source_method, "multipos");
  const auto refused = [&](const std::string& text, const std::string& expected) {
    const auto p = dir.write("bad.json", text);
    try {
      read_calibration_file(p);
      ADD_FAILURE() << "accepted " << text;
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find(p + ": " + expected), std::string::npos) << e.what();
    }
  };
  refused("{", "not JSON");
  refused(R"({"format":"other","version":1})", "format: expected");
  refused(R"({"format":"imutrack-calibration","version":2})", "version: expected 1");
  refused(R"({"format":"imutrack-calibration","version":1,"gyro":{"bias":[1,2],"matrix":[]}})",
          "gyro.bias: expected an array of 3 numbers");
  refused(
      R"({"format":"imutrack-calibration","version":1,"gyro":{"bias":[1,2,3],"matrix":[[1,0,0],[0,1,0],[0,"x",1]]}})",
      "gyro.matrix[2][1]: expected a finite number");
}

TEST(CalibrateCli, BroadReplaysWithTheCalibratedBiasScoreAsWellOrBetter) {
  testing::TempDir dir;
  const struct {
    const char* trial;
    const char* window;
    double mean_of_rest_total_deg;  // tests/replay_test.cpp
  } trials[] = {{"02_undisturbed_slow_rotation_B", "0:38", 3.901},
                {"07_undisturbed_fast_rotation_B", "0:24.5", 3.105}};
  for (const auto& t : trials) {
    const std::string base = std::string(IMUTRACK_SOURCE_DIR) + "/recordings/broad/" + t.trial;
    const auto cal = dir.file(std::string(t.trial) + ".json");
    const auto r = testing::run_imutrack("calibrate bias " + base + ".csv.gz --window " + t.window +
                                         " -o " + cal);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("gyro bias: 0.20"), std::string::npos) << r.out;  // deg/s, 3.5 mrad/s
    ReplayOptions options;
    options.log_path = base + ".csv.gz";
    options.truth_path = base + "_truth.csv.gz";
    options.segments_path = base + "_movement_segments.csv";
    options.tracker.gyro_bias_rad_s = read_calibration_file(cal).gyro->bias;
    options.tracker.mode = TrackingMode::gyro;  // the bias alone, as the published figures
    const double total = run_replay(options).score->rms.total_deg();
    std::printf("%s: calibrated %.3f deg, mean of rest %.3f deg\n", t.trial, total,
                t.mean_of_rest_total_deg);
    EXPECT_LT(total, t.mean_of_rest_total_deg + 0.01);  // the same (within 0.3 %) or better
  }
}

TEST(CalibrateCli, RefusesLogsWithoutARest) {
  testing::TempDir dir;
  std::string text = "t_s,gx,gy,gz\n";
  for (int k = 0; k < 2000; ++k) {
    text += std::to_string(k * 0.01) + "," + std::to_string(std::sin(k * 0.37)) + ",0,0\n";
  }
  const auto r = testing::run_imutrack("calibrate bias " + dir.write("moving.csv", text) +
                                       " --window 100:200");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no rest found"), std::string::npos) << r.err;
}

// A steady turn fits as a bias to four decimals: 0.2 rad/s about the vertical was written as a
// bias of 199.9995 mrad/s with exit 0. Refused with the reason and nothing written, whatever the
// axis; --force writes it with a warning.
TEST(CalibrateCli, ASteadyTurnIsNoRestAndWritesNothing) {
  testing::TempDir dir;
  for (const char* axis : {"z", "x"}) {
    std::string text = "t_s,gx,gy,gz,ax,ay,az\n";
    for (int k = 0; k < 3000; ++k) {
      const double t = k * 0.01, turned = 0.2 * t, noise = 1e-3 * std::sin(k * 1.37);
      const bool about_z = axis[0] == 'z';
      text += std::to_string(t) + "," + std::to_string((about_z ? 0 : 0.2) + noise) + "," +
              std::to_string(noise) + "," + std::to_string((about_z ? 0.2 : 0) - noise) + ",0," +
              std::to_string(about_z ? 0 : 9.81 * std::sin(turned)) + "," +
              std::to_string(about_z ? 9.81 : 9.81 * std::cos(turned)) + "\n";
    }
    const std::string log = dir.write(std::string("turn_") + axis + ".csv", text);
    const std::string cal = dir.file("bias.json");
    const auto r = testing::run_imutrack("calibrate bias " + log + " --window 0:30 -o " + cal);
    EXPECT_EQ(r.exit_code, 1) << axis << ": " << r.out;
    EXPECT_NE(r.err.find("not at rest in 0.000..29.990 s"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(cal)) << axis;
    const auto forced =
        testing::run_imutrack("calibrate bias " + log + " --window 0:30 --force -o " + cal);
    EXPECT_EQ(forced.exit_code, 0) << forced.err;
    EXPECT_NE(forced.err.find("(written: --force)"), std::string::npos) << forced.err;
    EXPECT_TRUE(std::filesystem::exists(cal)) << axis;
    std::filesystem::remove(cal);
  }
}

TEST(CalibrateCli, ACorruptedSampleIsSkippedNotLearned) {
  // 30 s at rest with a bias, and two corrupted rows: a rate no IMU reports and a NaN. Before,
  // the first became a bias of 3e304 rad/s and the second a bias of NaN, written with exit 0.
  testing::TempDir dir;
  std::string text = "t_s,gx,gy,gz\n";
  for (int k = 0; k < 3000; ++k) {
    const double noise = 1e-3 * std::sin(k * 1.37);
    const char* gx = k == 1000 ? "1e200" : k == 2000 ? "nan" : nullptr;
    text += std::to_string(k * 0.01) + "," + (gx ? gx : std::to_string(0.004 + noise)) + "," +
            std::to_string(-0.002 + noise) + ",0.001\n";
  }
  const auto cal = dir.file("bias.json");
  const auto r = testing::run_imutrack("calibrate bias " + dir.write("rest.csv", text) +
                                       " --window 0:30 -o " + cal);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("2 samples skipped"), std::string::npos) << r.err;
  const Eigen::Vector3d bias = read_calibration_file(cal).gyro->bias;
  EXPECT_LT((bias - Eigen::Vector3d(0.004, -0.002, 0.001)).norm(), 1e-4) << bias.transpose();
}

}  // namespace
}  // namespace imutrack
