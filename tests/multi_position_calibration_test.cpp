// The multi-position calibration (Tedaldi et al.): synthetic sessions with known errors, the
// analytic Jacobian of the gyro fit, the advice on poor data, and the bundled Xsens recording.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "imutrack/calibration/accel_pose_fit.hpp"
#include "imutrack/calibration/calibration_file.hpp"
#include "imutrack/calibration/gyro_pose_fit.hpp"
#include "imutrack/calibration/multi_position_calibration.hpp"
#include "imutrack/logs/sample_log_reader.hpp"
#include "imutrack/logs/sample_log_writer.hpp"
#include "support/run_command.hpp"
#include "support/synthetic_motion.hpp"
#include "support/temp_dir.hpp"

namespace imutrack {
namespace {

// Tedaldi's T K: upper-triangular unit-diagonal T (3 angles) times the scales.
Eigen::Matrix3d tedaldi_accel_matrix(const Eigen::Vector3d& alpha, const Eigen::Vector3d& scale) {
  AccelPoseModel m;
  m.misalignment = alpha;
  m.scale = scale;
  return m.matrix();
}

// A raw-count sensor like the bundled Xsens: 16-bit offsets, a few per cent of scale error and
// 5-30 mrad of misalignment on both sensors.
testing::MultiPositionSession raw_count_session() {
  testing::MultiPositionSession s;
  s.gravity_m_s2 = 9.81744;
  s.accel_matrix = tedaldi_accel_matrix({0.004, -0.009, 0.021}, {2.41e-3, 2.43e-3, 2.40e-3});
  s.accel_bias = {33124, 33275, 32364};
  Eigen::Matrix3d t;
  t << 1, -0.006, 0.002, 0.008, 1, 0.03, -0.025, 0.005, 1;
  s.gyro_matrix = t * Eigen::Vector3d(1.0 / 6258, 1.03 / 6258, 0.98 / 6258).asDiagonal();
  s.gyro_bias = {32772, 32456, 32511};
  s.gyro_noise = 2.0;   // counts
  s.accel_noise = 3.0;  // counts
  s.seed = 7;
  return s;
}

void expect_matrix_within_one_percent(const Eigen::Matrix3d& fitted, const Eigen::Matrix3d& truth,
                                      double floor) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(fitted(r, c), truth(r, c), std::max(0.01 * std::abs(truth(r, c)), floor))
          << "element (" << r << ", " << c << ")";
    }
  }
}

TEST(AccelPoseFit, RecoversBiasScaleAndMisalignmentFromExactPoses) {
  const Eigen::Vector3d alpha(0.01, -0.02, 0.015), scale(1.02, 0.97, 1.05), bias(0.3, -0.2, 0.5);
  const Eigen::Matrix3d inverse = tedaldi_accel_matrix(alpha, scale).inverse();
  std::mt19937 rng(3);
  std::normal_distribution<double> n;
  std::vector<Eigen::Vector3d> poses;
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d up = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
    poses.push_back(inverse * (9.81 * up) + bias);
  }
  const AccelPoseFit fit = fit_accel_to_poses(poses, 9.81);
  ASSERT_TRUE(fit.converged);
  EXPECT_LT((fit.model.misalignment - alpha).norm(), 1e-9);
  EXPECT_LT((fit.model.scale - scale).norm(), 1e-9);
  EXPECT_LT((fit.model.bias - bias).norm(), 1e-9);
  EXPECT_LT(fit.rms_norm_error_m_s2, 1e-9);
  EXPECT_THROW(fit_accel_to_poses({poses.begin(), poses.begin() + 8}, 9.81), std::invalid_argument);
}

TEST(AccelPoseFit, SphereThroughPointsGivesCentreAndRadius) {
  const Eigen::Vector3d centre(32768, 32000, 33000);
  std::vector<Eigen::Vector3d> points;
  std::mt19937 rng(5);
  std::normal_distribution<double> n;
  for (int i = 0; i < 10; ++i) {
    points.push_back(centre + 4000 * Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized());
  }
  Eigen::Vector3d c;
  double r = 0;
  fit_sphere(points, c, r);
  EXPECT_LT((c - centre).norm(), 1e-6);
  EXPECT_NEAR(r, 4000, 1e-6);
}

TEST(GyroPoseFit, AnalyticJacobianMatchesCentralDifferences) {
  testing::MultiPositionSession session;
  session.poses = 3;
  session.initial_rest_s = 1;
  const auto samples = session.samples();
  // The second turn, with made-up up directions: the Jacobian does not depend on them matching.
  PoseTransition tr;
  tr.first = static_cast<std::size_t>((1 + 3 + 1) * 100);
  tr.last = tr.first + 220;
  tr.up_before = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  tr.up_after = Eigen::Vector3d(-0.2, 0.1, 0.9).normalized();
  Eigen::Matrix3d m;
  m << 1.02, 0.01, -0.03, 0.02, 0.97, 0.015, -0.01, 0.04, 1.01;
  const Eigen::Vector3d bias(0.01, -0.02, 0.005);
  Eigen::Matrix<double, 3, 9, Eigen::RowMajor> analytic;
  transition_residual(samples, tr, bias, m, analytic.data());
  for (int j = 0; j < 9; ++j) {
    const double h = 1e-6;
    Eigen::Matrix3d plus = m, minus = m;
    plus(j / 3, j % 3) += h;
    minus(j / 3, j % 3) -= h;
    const Eigen::Vector3d numeric = (transition_residual(samples, tr, bias, plus, nullptr) -
                                     transition_residual(samples, tr, bias, minus, nullptr)) /
                                    (2 * h);
    EXPECT_LT((analytic.col(j) - numeric).norm(), 1e-6 * std::max(1.0, numeric.norm()))
        << "column " << j << ": analytic " << analytic.col(j).transpose() << " numeric "
        << numeric.transpose();
  }
}

TEST(MultiPositionCalibration, RecoversRawCountSensorWithinOnePercent) {
  const testing::MultiPositionSession session = raw_count_session();
  MultiPositionParams params;
  params.gravity_m_s2 = session.gravity_m_s2;
  params.raw_counts = true;  // scale searched, not given
  const MultiPositionCalibration c = calibrate_multi_position(session.samples(), params);
  ASSERT_EQ(c.intervals.size(), static_cast<std::size_t>(session.poses + 1));
  ASSERT_TRUE(c.accel.converged);
  ASSERT_TRUE(c.gyro.converged);
  // Accelerometer: T K to 1% of each element (the floor: 1% of the scale, for the zeros).
  expect_matrix_within_one_percent(c.accel.model.matrix(), session.accel_matrix, 2.4e-5);
  // Bias in counts: 1% of the offset from mid-range would be loose; the noise floor is the pose
  // mean's error, well under a count. Require 1 count (0.01% of the offset).
  EXPECT_LT((c.accel.model.bias - session.accel_bias).cwiseAbs().maxCoeff(), 1.0);
  EXPECT_LT((c.gyro_bias.bias_rad_s - session.gyro_bias).cwiseAbs().maxCoeff(), 0.05);
  expect_matrix_within_one_percent(c.gyro.matrix, session.gyro_matrix, 1.6e-6);
  EXPECT_LT(c.max_norm_error_fraction, 1e-4);
  EXPECT_LT(c.gyro.rms_residual_deg, 0.1);
  EXPECT_TRUE(c.warnings.empty()) << c.warnings.front();
}

TEST(MultiPositionCalibration, SiUnitsStartFromIdentity) {
  testing::MultiPositionSession session;
  session.accel_matrix = tedaldi_accel_matrix({0.01, 0.005, -0.012}, {1.03, 0.98, 1.01});
  session.accel_bias = {0.2, -0.15, 0.3};
  Eigen::Matrix3d t;
  t << 1, 0.01, -0.02, -0.015, 1, 0.005, 0.02, -0.01, 1;
  session.gyro_matrix = t * Eigen::Vector3d(1.02, 0.99, 0.97).asDiagonal();
  session.gyro_bias = {3.5e-3, 2.1e-3, -4.0e-3};
  session.gyro_noise = 1.7e-3;
  session.accel_noise = 0.01;
  MultiPositionParams params;
  params.gravity_m_s2 = session.gravity_m_s2;
  const MultiPositionCalibration c = calibrate_multi_position(session.samples(), params);
  expect_matrix_within_one_percent(c.accel.model.matrix(), session.accel_matrix, 0.01);
  EXPECT_LT((c.accel.model.bias - session.accel_bias).norm(), 0.01 * session.accel_bias.norm());
  EXPECT_LT((c.gyro_bias.bias_rad_s - session.gyro_bias).norm(), 0.01 * session.gyro_bias.norm());
  expect_matrix_within_one_percent(c.gyro.matrix, session.gyro_matrix, 0.01);
}

TEST(MultiPositionCalibration, TooFewPosesIsAnErrorThatSaysWhatToRecord) {
  testing::MultiPositionSession session;
  session.gyro_noise = 1.7e-3;
  session.accel_noise = 0.01;
  session.poses = 5;
  try {
    calibrate_multi_position(session.samples(), {});
    FAIL() << "expected CalibrationDataError";
  } catch (const CalibrationDataError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("found 6 static poses"), std::string::npos) << what;
    EXPECT_NE(what.find("12 or more orientations"), std::string::npos) << what;
  }
  session.poses = 10;  // 11 in all: enough to fit, with a warning
  const auto c = calibrate_multi_position(session.samples(), {});
  ASSERT_FALSE(c.warnings.empty());
  EXPECT_NE(c.warnings.front().find("only 11 static poses"), std::string::npos);
}

TEST(MultiPositionCalibration, BundledXsensRecordingCalibratesToWithinATenthOfAPercentOfG) {
  const auto samples = read_sample_log(std::string(IMUTRACK_SOURCE_DIR) +
                                       "/recordings/imu_tk_xsens/xsens_raw_counts.csv.gz");
  MultiPositionParams params;
  params.gravity_m_s2 = 9.81744;  // the method's set-up for this data (recordings/README.md)
  params.raw_counts = true;
  params.static_detection.initial_rest_s = 50;
  const MultiPositionCalibration c = calibrate_multi_position(samples, params);
  EXPECT_EQ(c.intervals.size(), 38u);  // 50 s of rest, then 37 poses
  EXPECT_TRUE(c.accel.converged);
  EXPECT_TRUE(c.gyro.converged);
  for (std::size_t i = 0; i < c.accel.norm_error_m_s2.size(); ++i) {
    EXPECT_LT(std::abs(c.accel.norm_error_m_s2[i]), 1e-3 * params.gravity_m_s2) << "pose " << i;
  }
  EXPECT_LT(c.gyro.rms_residual_deg, 1.0);
  // The same minimum from the nominal scale guess the imu_tk set-up gives (1/6258 rad/s/count).
  params.gyro_scale_guess = 1.0 / 6258;
  const MultiPositionCalibration from_nominal = calibrate_multi_position(samples, params);
  EXPECT_LT((from_nominal.gyro.matrix - c.gyro.matrix).norm(), 1e-6 * c.gyro.matrix.norm());
}

// The last row of an orientation CSV: its quaternion (columns qw, qx, qy, qz after t_s).
Eigen::Quaterniond last_orientation(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  double t = 0, w = 0, x = 0, y = 0, z = 0;
  EXPECT_EQ(std::sscanf(last.c_str(), "%lf,%lf,%lf,%lf,%lf", &t, &w, &x, &y, &z), 5) << last;
  return Eigen::Quaterniond(w, x, y, z);
}

TEST(CalibrateCli, MultiposWritesAFileThatReplayApplies) {
  testing::TempDir dir;
  const testing::MultiPositionSession session = raw_count_session();
  const auto samples = session.samples();
  const std::string log = dir.file("poses.csv");
  {
    SampleLogWriter writer(log, {.accel = true});
    for (const auto& s : samples) writer.write(s);
    writer.close();
  }
  const std::string cal = dir.file("cal.json");
  const auto r =
      testing::run_imutrack("calibrate multipos " + log + " --raw --gravity 9.81744 -o " + cal);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("static poses: 25"), std::string::npos) << r.out;
  const Calibration file = read_calibration_file(cal);
  ASSERT_TRUE(file.gyro && file.accel);
  EXPECT_EQ(file.source_method, "multipos");
  expect_matrix_within_one_percent(file.gyro->matrix, session.gyro_matrix, 1.6e-6);

  // Replayed with it, the gyro alone carries the orientation through all 24 turns: at the end,
  // the calibrated accelerometer rotated into the world points up (to within 0.5°).
  const std::string out = dir.file("out.csv");
  const auto replay =
      testing::run_imutrack("replay " + log + " --calibration " + cal + " -o " + out);
  ASSERT_EQ(replay.exit_code, 0) << replay.err;
  const Eigen::Vector3d f = file.accel->matrix * (*samples.back().accel_m_s2 - file.accel->bias);
  const Eigen::Vector3d up = last_orientation(out) * f.normalized();
  EXPECT_LT(std::acos(std::min(1.0, up.z())) * 180 / M_PI, 0.5) << up.transpose();

  const auto few = testing::run_imutrack("calibrate multipos " + log + " --min-static 100");
  EXPECT_EQ(few.exit_code, 1);
  EXPECT_NE(few.err.find(log + ": found 0 static poses"), std::string::npos) << few.err;
}

}  // namespace
}  // namespace imutrack
