// Magnetometer hard and soft iron (calibration/mag_fit.hpp): a known distortion recovered from
// uneven, noisy turns; too few directions warned about; the fit applied by the tracker; the
// command line; and the spread of the field's norm on the bundled real recordings.
#include "imutrack/calibration/mag_fit.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include <Eigen/Geometry>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "imutrack/calibration/calibration_file.hpp"
#include "imutrack/logs/sample_log_reader.hpp"
#include "imutrack/logs/sample_log_writer.hpp"
#include "imutrack/tracker/s3.hpp"
#include "imutrack/tracker/tracker.hpp"
#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

namespace imutrack {
namespace {

constexpr double kFieldUt = 48.0;

// The soft iron the sensor sees: raw = A⁻¹ f + b for a true field f.
struct Distortion {
  Eigen::Matrix3d a;  ///< what the calibration must find (up to the unit it keeps)
  Eigen::Vector3d b{25.0, -14.0, 40.0};
  Distortion() {
    const Eigen::Matrix3d r =
        Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    a = r * Eigen::Vector3d(1.15, 0.9, 1.02).asDiagonal() * r.transpose();
  }
  Eigen::Vector3d raw(const Eigen::Vector3d& field) const { return a.inverse() * field + b; }
};

// Directions drawn unevenly: most of them in the upper half, as a hand turning a board does.
std::vector<Eigen::Vector3d> turned_readings(const Distortion& d, std::size_t n, double noise_ut,
                                             unsigned seed, bool planar = false) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<Eigen::Vector3d> out;
  while (out.size() < n) {
    Eigen::Vector3d u(normal(rng), normal(rng), planar ? 0.05 * normal(rng) : normal(rng));
    u.normalize();
    if (!planar && u.z() < 0 && uniform(rng) < 0.7) continue;  // the lower half, thinly
    const Eigen::Vector3d noise(normal(rng), normal(rng), normal(rng));
    out.push_back(d.raw(kFieldUt * u) + noise_ut * noise);
  }
  return out;
}

// The fit keeps the raw unit: its matrix is A scaled by (fitted norm / true norm).
double matrix_error(const MagFit& fit, const Distortion& d) {
  return (fit.matrix * kFieldUt / fit.field_norm - d.a).norm() / d.a.norm();
}

TEST(MagFit, RecoversAKnownHardAndSoftIronFromUnevenNoisyTurns) {
  const Distortion d;
  const MagFit fit = fit_mag_calibration(turned_readings(d, 2000, 0.3, 1));
  EXPECT_LT((fit.bias - d.b).norm() / kFieldUt, 0.01) << fit.bias.transpose();
  EXPECT_LT(matrix_error(fit, d), 0.01) << fit.matrix;
  EXPECT_LT(fit.fitted_norm_spread, 0.01);
  EXPECT_GT(fit.raw_norm_spread, 5 * fit.fitted_norm_spread);
  EXPECT_GT(fit.coverage, kMinMagCoverage);
  EXPECT_TRUE(fit.warnings.empty());
  EXPECT_TRUE(fit.matrix.isApprox(fit.matrix.transpose()));  // symmetric: no rotation in it
}

TEST(MagFit, ADisturbanceDoesNotPullTheFit) {
  const Distortion d;
  auto readings = turned_readings(d, 2000, 0.3, 2);
  // A magnet passing: one reading in twenty off by 30 µT.
  for (std::size_t i = 0; i < readings.size(); i += 20) readings[i] += Eigen::Vector3d(30, 0, 0);
  const MagFit fit = fit_mag_calibration(readings);
  EXPECT_LT((fit.bias - d.b).norm() / kFieldUt, 0.01) << fit.bias.transpose();
  EXPECT_LT(matrix_error(fit, d), 0.02) << fit.matrix;
}

// Turns about one axis leave the soft iron undetermined: the fit is a sphere (hard iron only), and
// says so; a hard iron alone is recovered from them.
TEST(MagFit, TurnsAboutOneAxisOnlyFitTheHardIronAlone) {
  const Distortion d;
  const MagFit fit = fit_mag_calibration(turned_readings(d, 1000, 0.3, 3, true));
  EXPECT_LT(fit.coverage, kMinMagCoverage);
  EXPECT_EQ(fit.shape, MagFitShape::sphere);
  EXPECT_EQ(fit.matrix, Eigen::Matrix3d::Identity());
  ASSERT_FALSE(fit.warnings.empty());
  EXPECT_NE(fit.warnings.front().find("fitted the hard iron only (a sphere)"), std::string::npos);
  Distortion hard_only;
  hard_only.a.setIdentity();
  const MagFit sphere = fit_mag_calibration(turned_readings(hard_only, 1000, 0.3, 3, true));
  EXPECT_EQ(sphere.shape, MagFitShape::sphere);
  EXPECT_LT((sphere.bias - hard_only.b).head<2>().norm() / kFieldUt, 0.01) << sphere.bias;
  EXPECT_FALSE(why_not_applicable(sphere)) << *why_not_applicable(sphere);
  EXPECT_THROW(fit_mag_calibration(std::vector<Eigen::Vector3d>(10)), std::invalid_argument);
}

// Readings of a sensor already calibrated, in a field that varies by 2% where it was turned: the
// fit removes little of that spread, and is not worth applying.
TEST(MagFit, AFitThatExplainsLittleOfTheNormsSpreadIsNotApplicable) {
  Distortion none;
  none.a.setIdentity();
  none.b = Eigen::Vector3d(0.3, -0.2, 0.1);
  auto readings = turned_readings(none, 2000, 0.3, 6);
  for (std::size_t k = 0; k < readings.size(); ++k)
    readings[k] *= 1.0 + 0.03 * std::sin(0.01 * static_cast<double>(k));  // a gradient, walked
  const MagFit fit = fit_mag_calibration(readings);
  EXPECT_EQ(fit.shape, MagFitShape::ellipsoid);
  const auto why = why_not_applicable(fit);
  ASSERT_TRUE(why);
  EXPECT_NE(why->find("the fit explains little of how the field's norm varies"), std::string::npos);
  EXPECT_FALSE(
      why_not_applicable(fit_mag_calibration(turned_readings(Distortion{}, 2000, 0.3, 1))));
}

// The tracker corrects each reading with the fit: its heading from distorted readings is the one
// undistorted readings give.
TEST(MagFit, TheTrackerAppliesTheCorrection) {
  const Distortion d;
  const MagFit fit = fit_mag_calibration(turned_readings(d, 2000, 0.1, 4));
  TrackerParams calibrated, ideal;
  calibrated.mode = ideal.mode = TrackingMode::nine_d;
  calibrated.mag_bias = fit.bias;
  calibrated.mag_matrix = fit.matrix;
  Tracker with_fit(calibrated), truth(ideal), uncorrected(ideal);
  const Eigen::Vector3d field(0.0, 22.0, -42.0);  // north and down, µT
  ImuSample s;
  s.gyro_rad_s.setZero();
  s.accel_m_s2 = Eigen::Vector3d(0, 0, 9.81);
  double angle_fit = 0, angle_raw = 0;
  for (int k = 0; k < 2000; ++k) {
    s.t_s = 0.01 * k;
    s.mag_uT = d.raw(field);
    const Eigen::Quaterniond q_fit = with_fit.update(s).q;
    const Eigen::Quaterniond q_raw = uncorrected.update(s).q;
    s.mag_uT = field;
    const Eigen::Quaterniond q_true = truth.update(s).q;
    angle_fit = s3::rotation_angle(q_fit.conjugate() * q_true);
    angle_raw = s3::rotation_angle(q_raw.conjugate() * q_true);
  }
  EXPECT_LT(angle_fit * 180 / 3.141592653589793, 1.0);
  EXPECT_GT(angle_raw * 180 / 3.141592653589793, 10.0);  // the distortion turns the heading
}

TEST(CalibrateMagCli, WritesTheMagSectionKeepingTheOthers) {
  testing::TempDir dir;
  const Distortion d;
  const auto readings = turned_readings(d, 1500, 0.3, 5);
  const std::string log = dir.file("turns.csv");
  {
    SampleLogWriter w(log, {.accel = true, .mag = true});
    for (std::size_t k = 0; k < readings.size(); ++k) {
      ImuSample s;
      s.t_s = 0.01 * static_cast<double>(k);
      s.accel_m_s2 = Eigen::Vector3d(0, 0, 9.81);
      s.mag_uT = readings[k];
      w.write(s);
    }
    w.close();
  }
  const std::string cal = dir.file("cal.json");
  Calibration before;
  before.gyro =
      SensorCalibration{Eigen::Vector3d(0.001, 0.002, 0.003), Eigen::Matrix3d::Identity()};
  write_calibration_file(cal, before);
  const auto r = testing::run_imutrack("calibrate mag " + log + " -o " + cal);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("kept the gyro section of " + cal), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("spread of the norm"), std::string::npos) << r.out;
  const Calibration after = read_calibration_file(cal);
  ASSERT_TRUE(after.gyro && after.mag);
  EXPECT_EQ(after.gyro->bias, before.gyro->bias);
  EXPECT_LT((after.mag->bias - d.b).norm() / kFieldUt, 0.01);
  EXPECT_EQ(after.source_method, "mag");
  const auto few = testing::run_imutrack("calibrate mag " + log + " --window 0:0.1");
  EXPECT_EQ(few.exit_code, 2);
  EXPECT_NE(few.err.find("the fit needs at least 20"), std::string::npos) << few.err;
}

// Readings that cannot determine a fit (all zero, constant, not finite) are refused with exit 1
// and nothing written; so are x-io's sample (turned about one axis, in a field that varies by 5%)
// and BROAD 07 (calibrated by the dataset), whose fits explain little, unless --force.
TEST(CalibrateMagCli, RefusesWhatCannotBeFittedAndWritesNothing) {
  testing::TempDir dir;
  const auto log_of = [&](const std::string& name, const std::string& field) {
    std::string text = "t_s,gx,gy,gz,mx,my,mz\n";
    for (int k = 0; k < 500; ++k) text += std::to_string(k * 0.01) + ",0,0,0," + field + "\n";
    return dir.write(name, text);
  };
  const std::string cal = dir.file("mag.json");
  for (const auto& [log, why] :
       {std::pair{log_of("zero.csv", "0,0,0"), "every magnetometer reading is zero"},
        std::pair{log_of("constant.csv", "20,5,-40"), "the magnetometer readings do not change"}}) {
    const auto r = testing::run_imutrack("calibrate mag " + log + " -o " + cal);
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_NE(r.err.find(why), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("Residual"), std::string::npos) << "no solver dump: " << r.err;
    EXPECT_FALSE(std::filesystem::exists(cal));
  }
  for (const std::string name :
       {"xio_fusion/sensor_data", "broad/07_undisturbed_fast_rotation_B"}) {
    const std::string log = std::string(IMUTRACK_SOURCE_DIR) + "/recordings/" + name + ".csv.gz";
    const auto r = testing::run_imutrack("calibrate mag " + log + " -o " + cal);
    EXPECT_EQ(r.exit_code, 1) << name;
    EXPECT_NE(r.err.find("the fit explains little"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("fitted the hard iron only (a sphere)"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(cal));
  }
  const std::string xio =
      std::string(IMUTRACK_SOURCE_DIR) + "/recordings/xio_fusion/sensor_data.csv.gz";
  EXPECT_EQ(testing::run_imutrack("calibrate mag " + xio + " --force -o " + cal).exit_code, 0);
  EXPECT_TRUE(std::filesystem::exists(cal));
}

// The bundled recordings with a magnetometer: how much the field's norm spreads before and after.
// Sensors turned in a room: the fit should at least not narrow the directions it was given into a
// wider spread. (x-io's sample turns about one axis only: its coverage is warned about.)
TEST(MagFit, OnTheBundledRecordingsTheNormSpreadsLess) {
  for (const std::string name :
       {"broad/02_undisturbed_slow_rotation_B", "broad/07_undisturbed_fast_rotation_B",
        "xio_fusion/sensor_data"}) {
    std::vector<Eigen::Vector3d> readings;
    std::size_t k = 0;
    for (const ImuSample& s :
         read_sample_log(std::string(IMUTRACK_SOURCE_DIR) + "/recordings/" + name + ".csv.gz")) {
      // Every fifth reading: thousands are plenty for nine parameters.
      if (k++ % 5 == 0 && s.mag_uT && s.mag_uT->allFinite()) readings.push_back(*s.mag_uT);
    }
    const MagFit fit = fit_mag_calibration(readings);
    std::printf("%s: %zu readings, field %.2f, norm spread %.2f%% -> %.2f%%, coverage %.3f\n",
                name.c_str(), fit.readings, fit.field_norm, 100 * fit.raw_norm_spread,
                100 * fit.fitted_norm_spread, fit.coverage);
    EXPECT_LE(fit.fitted_norm_spread, fit.raw_norm_spread) << name;
  }
}

}  // namespace
}  // namespace imutrack
