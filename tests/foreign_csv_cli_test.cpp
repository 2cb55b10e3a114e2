// A CSV in another program's layout, as a user brings it: a BROAD trial rewritten the way a phone
// logger writes (ms, deg/s, g) scores as the original in replay, and calibrate and allan read it
// with the same --columns. And a run that integrated nothing is an error that says why.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <numbers>
#include <string>

#include "imutrack/logs/sample_log_reader.hpp"
#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

namespace imutrack {
namespace {

using testing::run_imutrack;
using testing::TempDir;

const std::string kTrial =
    std::string(IMUTRACK_SOURCE_DIR) + "/recordings/broad/07_undisturbed_fast_rotation_B";

// The trial's samples as a phone logger's CSV: time in ms, gyro in deg/s, accel in g, a text
// column between, a UTF-8 byte order mark and CRLF line ends. With names, a header the reader
// should recognise; without, one only --columns can read.
std::string write_phone_csv(TempDir& dir, const std::string& name, bool recognisable_names) {
  const std::vector<ImuSample> samples = read_sample_log(kTrial + ".csv.gz");
  const std::string path = dir.file(name);
  std::ofstream out(path, std::ios::binary);
  out << "\xEF\xBB\xBF"
      << (recognisable_names ? "timestamp_ms,gyro_x_dps,gyro_y_dps,gyro_z_dps,event,acc_x_g,"
                               "acc_y_g,acc_z_g,mag_x_uT,mag_y_uT,mag_z_uT\r\n"
                             : "c1,c2,c3,c4,c5,c6,c7,c8,c9,c10,c11\r\n");
  constexpr double kDeg = 180.0 / std::numbers::pi, kG = 9.80665;
  char row[512];
  for (const ImuSample& s : samples) {
    const Eigen::Vector3d w = s.gyro_rad_s * kDeg, a = *s.accel_m_s2 / kG, m = *s.mag_uT;
    // 17 significant digits: the conversion, not the printing, is what is compared.
    std::snprintf(row, sizeof row,
                  "%.17g,%.17g,%.17g,%.17g,tap,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\r\n",
                  s.t_s * 1e3, w.x(), w.y(), w.z(), a.x(), a.y(), a.z(), m.x(), m.y(), m.z());
    out << row;
  }
  return path;
}

// "RMS error: total X deg, heading Y deg, inclination Z deg" as three numbers.
std::array<double, 3> rms_of(const std::string& report) {
  std::array<double, 3> v{-1, -1, -1};
  const auto at = report.find("RMS error: total ");
  if (at != std::string::npos) {
    std::sscanf(report.c_str() + at, "RMS error: total %lf deg, heading %lf deg, inclination %lf",
                &v[0], &v[1], &v[2]);
  }
  return v;
}

TEST(ForeignCsvCli, APhoneStyleTrialScoresAsTheOriginalInEveryMode) {
  TempDir dir;
  const std::string named = write_phone_csv(dir, "phone.csv", true);
  const std::string unnamed = write_phone_csv(dir, "bare.csv", false);
  const std::string score =
      " --truth " + kTrial + "_truth.csv.gz --segments " + kTrial + "_movement_segments.csv";
  for (const char* mode : {"6d", "9d"}) {
    const auto original = run_imutrack("replay " + kTrial + ".csv.gz --mode " + mode + score);
    ASSERT_EQ(original.exit_code, 0) << original.err;
    const auto recognised =
        run_imutrack("replay " + named + " --mode " + std::string(mode) + score);
    ASSERT_EQ(recognised.exit_code, 0) << recognised.err;
    EXPECT_NE(recognised.out.find("columns read as: t=timestamp_ms [ms], gx=gyro_x_dps [dps]"),
              std::string::npos)
        << recognised.out;
    const auto given =
        run_imutrack("replay " + unnamed + " --mode " + std::string(mode) + score +
                     " --columns t:ms,gx:dps,gy:dps,gz:dps,_,ax:g,ay:g,az:g,mx:uT,my:uT,mz:uT");
    ASSERT_EQ(given.exit_code, 0) << given.err;
    const auto want = rms_of(original.out);
    ASSERT_GT(want[0], 0.0) << original.out;
    for (const auto* r : {&recognised, &given}) {
      const auto got = rms_of(r->out);
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(got[i], want[i], 0.01) << mode << "\n" << r->out;
    }
  }
}

TEST(ForeignCsvCli, CalibrateAndAllanTakeTheSameColumns) {
  if (!IMUTRACK_WITH_CALIBRATION) GTEST_SKIP() << "built without calibrate (IMUTRACK_CALIBRATION)";
  TempDir dir;
  const std::string unnamed = write_phone_csv(dir, "bare.csv", false);
  const std::string columns = " --columns t:ms,gx:dps,gy:dps,gz:dps,_,ax:g,ay:g,az:g";
  const auto original = run_imutrack("calibrate bias " + kTrial + ".csv.gz --window 0:20");
  ASSERT_EQ(original.exit_code, 0) << original.err;
  const auto converted = run_imutrack("calibrate bias " + unnamed + " --window 0:20" + columns);
  ASSERT_EQ(converted.exit_code, 0) << converted.err;
  // The report's first line is the bias: the same to the digits printed.
  EXPECT_EQ(converted.out.substr(0, converted.out.find('\n')),
            original.out.substr(0, original.out.find('\n')));
  const auto allan = run_imutrack("allan " + unnamed + " --window 0:20" + columns);
  const auto allan_original = run_imutrack("allan " + kTrial + ".csv.gz --window 0:20");
  ASSERT_EQ(allan.exit_code, 0) << allan.err;
  ASSERT_EQ(allan_original.exit_code, 0) << allan_original.err;
  EXPECT_EQ(allan.out.substr(0, allan.out.find('\n')),
            allan_original.out.substr(0, allan_original.out.find('\n')));
  // Without --columns, the bare header is refused with the way out named.
  const auto refused = run_imutrack("calibrate bias " + unnamed);
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.err.find("bare.csv:1: missing column \"t_s\""), std::string::npos)
      << refused.err;
  EXPECT_NE(refused.err.find("--columns"), std::string::npos) << refused.err;
}

TEST(ForeignCsvCli, ABadLayoutIsAUsageErrorNamingTheOption) {
  TempDir dir;
  const auto log = dir.write("l.csv", "t_s,gx,gy,gz\n0,0,0,1\n0.5,0,0,1\n");
  const auto r = run_imutrack("replay " + log + " --columns t:min,gx,gy,gz");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--columns: column t: unit \"min\" is not one of s|ms|us|ns"),
            std::string::npos)
      << r.err;
  const auto other = run_imutrack("replay " + log + " --protocol xsens --columns t,gx,gy,gz");
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.err.find("--columns"), std::string::npos) << other.err;
}

TEST(ForeignCsvCli, ARunThatIntegratedNothingIsAnErrorSayingWhy) {
  TempDir dir;
  struct Case {
    const char* name;
    const char* text;
    const char* why;
  };
  const Case cases[] = {
      {"header.csv", "t_s,gx,gy,gz\n", "nothing integrated: the log has no sample rows"},
      {"one.csv", "t_s,gx,gy,gz\n0,0,0,1\n", "one usable sample"},
      {"nan.csv", "t_s,gx,gy,gz\n0,nan,0,1\n0.01,nan,0,1\n0.02,nan,0,1\n",
       "every sample was refused (3 non-finite"},
      // Milliseconds read as seconds: every interval is a gap.
      {"ms.csv", "t_s,gx,gy,gz\n0,0,0,1\n10,0,0,1\n20,0,0,1\n",
       "every interval between samples was a gap longer than --max-gap (0.5 s)"},
  };
  for (const Case& c : cases) {
    const auto out = dir.file(std::string(c.name) + ".out");
    const auto r = run_imutrack("replay " + dir.write(c.name, c.text) + " -o " + out);
    EXPECT_EQ(r.exit_code, 1) << c.name;
    EXPECT_NE(r.err.find(std::string(c.name) + ": " + "nothing integrated: "), std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find(c.why), std::string::npos) << r.err;
    EXPECT_NE(r.out.find("replayed"), std::string::npos) << "the report still shows the counts";
  }
}

}  // namespace
}  // namespace imutrack
