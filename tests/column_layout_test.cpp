// --columns and header recognition: another program's CSV read as a sample log, in SI.
#include "imutrack/logs/column_layout.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <stdexcept>

#include "imutrack/logs/io_error.hpp"
#include "imutrack/logs/sample_log_reader.hpp"
#include "support/temp_dir.hpp"

namespace imutrack {
namespace {

using testing::TempDir;

constexpr double kG = 9.80665;
constexpr double kDeg = std::numbers::pi / 180.0;

TEST(ColumnLayout, ParsesNamesUnitsAndSkips) {
  const ColumnLayout l =
      parse_column_layout("t:ns,_,gx:deg/s,gy:dps,gz,ax:g,ay:mg,az:m/s^2,mx:arb,my:arb,mz:arb");
  ASSERT_EQ(l.count, 11u);
  EXPECT_EQ(l.columns[0].target, LayoutColumn::time);
  EXPECT_DOUBLE_EQ(l.columns[0].to_si, 1e-9);
  EXPECT_EQ(l.columns[1].target, LayoutColumn::skip);
  EXPECT_DOUBLE_EQ(l.columns[2].to_si, kDeg);
  EXPECT_DOUBLE_EQ(l.columns[3].to_si, kDeg);
  EXPECT_DOUBLE_EQ(l.columns[4].to_si, 1.0);
  EXPECT_DOUBLE_EQ(l.columns[5].to_si, kG);
  EXPECT_DOUBLE_EQ(l.columns[6].to_si, kG * 1e-3);
  EXPECT_DOUBLE_EQ(l.columns[7].to_si, 1.0);
  EXPECT_EQ(l.columns[9].target, LayoutColumn::mag);
  EXPECT_EQ(l.columns[9].axis, 1);
  EXPECT_EQ(l.mag_unit, "arbitrary");
  EXPECT_TRUE(l.has_time && l.has_gyro && l.has_accel && l.has_mag);
}

TEST(ColumnLayout, RefusesWhatIsNotALayoutSayingWhy) {
  const auto message = [](const char* spec) {
    try {
      parse_column_layout(spec);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message("t,gx,gy"), "the columns need gx, gy and gz");
  EXPECT_EQ(message("t,gx,gy,gz,ax,ay"), "accel needs ax, ay and az");
  EXPECT_EQ(message("t,t,gx,gy,gz"), "column t appears twice");
  EXPECT_EQ(message("t:min,gx,gy,gz"), "column t: unit \"min\" is not one of s|ms|us|ns");
  EXPECT_NE(message("t,gx,gy,gz,speed").find("column \"speed\": expected t, gx..gz"),
            std::string::npos);
}

TEST(ColumnLayout, RecognisesHeadersAsPeopleSpellThem) {
  const auto r = recognise_column_names({"timestamp_ms", "gyro_x_dps", "gyro_y_dps", "gyro_z_dps",
                                         "acc_x_g", "acc_y_g", "acc_z_g", "label"});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->mapping,
            "t=timestamp_ms [ms], gx=gyro_x_dps [dps], gy=gyro_y_dps [dps], gz=gyro_z_dps [dps], "
            "ax=acc_x_g [g], ay=acc_y_g [g], az=acc_z_g [g]");
  EXPECT_EQ(r->layout.count, 7u);  // the label column after them is not read
  EXPECT_DOUBLE_EQ(r->layout.columns[0].to_si, 1e-3);
  EXPECT_DOUBLE_EQ(r->layout.columns[1].to_si, kDeg);
  EXPECT_DOUBLE_EQ(r->layout.columns[4].to_si, kG);

  // Spaces, brackets, camelCase, UTF-8 units, and a column of something else in between.
  const auto s = recognise_column_names(
      {"Time (s)", "GyroX (rad/s)", "GyroY (rad/s)", "GyroZ (rad/s)", "Temperature",
       "AccelX [m/s²]", "AccelY [m/s²]", "AccelZ [m/s²]", "mag_x_µT", "mag_y_µT", "mag_z_µT"});
  ASSERT_TRUE(s);
  EXPECT_EQ(s->layout.count, 11u);
  EXPECT_EQ(s->layout.columns[4].target, LayoutColumn::skip);
  EXPECT_EQ(s->layout.columns[5].target, LayoutColumn::accel);
  EXPECT_EQ(s->layout.columns[10].target, LayoutColumn::mag);
  EXPECT_EQ(s->layout.columns[10].axis, 2);

  // Short names; no unit in the name: SI, and the mapping says it was assumed.
  const auto w = recognise_column_names({"time", "wx", "wy", "wz"});
  ASSERT_TRUE(w);
  EXPECT_NE(w->mapping.find("t=time [SI, assumed"), std::string::npos) << w->mapping;
  // mg is milli-g for an accelerometer, milligauss for a magnetometer.
  const auto m = recognise_column_names(
      {"t_us", "gx", "gy", "gz", "ax_mg", "ay_mg", "az_mg", "mx_mg", "my_mg", "mz_mg"});
  ASSERT_TRUE(m);
  EXPECT_DOUBLE_EQ(m->layout.columns[0].to_si, 1e-6);
  EXPECT_DOUBLE_EQ(m->layout.columns[4].to_si, kG * 1e-3);
  EXPECT_DOUBLE_EQ(m->layout.columns[7].to_si, 0.1);
}

TEST(ColumnLayout, RecognisesNothingRatherThanGuessWrong) {
  EXPECT_FALSE(recognise_column_names({"timestamp", "gyro_x", "gyro_y"}));  // no gz
  EXPECT_FALSE(recognise_column_names({"gyro_x", "gyro_y", "gyro_z"}));     // no time
  EXPECT_FALSE(
      recognise_column_names({"time_s", "timestamp_ms", "gyro_x", "gyro_y", "gyro_z"}));  // twice
  EXPECT_FALSE(
      recognise_column_names({"t", "gyro_x_counts", "gyro_y_counts", "gyro_z_counts"}));  // unit?
  // An accelerometer with two axes is not used, the rest is.
  const auto r = recognise_column_names({"t", "gx", "gy", "gz", "ax", "ay"});
  ASSERT_TRUE(r);
  EXPECT_FALSE(r->layout.has_accel);
}

TEST(SampleLogReaderColumns, ReadsAPhoneCsvWithBomCrlfAndTextColumnsInSi) {
  TempDir dir;
  const auto path = dir.write("phone.csv",
                              "\xEF\xBB\xBF# device: phone\r\n"
                              "timestamp_ms,gyro_x_dps,gyro_y_dps,gyro_z_dps,acc_x_g,acc_y_g,"
                              "acc_z_g,note\r\n"
                              "1000,90,0,-180,0,0,1,still\r\n"
                              "1010,0,45,0,0.5,0,1,moving\r\n");
  SampleLogReader reader(path);
  EXPECT_EQ(reader.columns_note().substr(0, 22), "t=timestamp_ms [ms], g");
  ASSERT_TRUE(reader.has_accel());
  EXPECT_FALSE(reader.has_mag());
  ImuSample s;
  ASSERT_TRUE(reader.next(s));
  EXPECT_DOUBLE_EQ(s.t_s, 1.0);
  EXPECT_DOUBLE_EQ(s.gyro_rad_s.x(), std::numbers::pi / 2.0);
  EXPECT_DOUBLE_EQ(s.gyro_rad_s.z(), -std::numbers::pi);
  EXPECT_DOUBLE_EQ(s.accel_m_s2->z(), kG);
  ASSERT_TRUE(reader.next(s));
  EXPECT_DOUBLE_EQ(s.t_s, 1.01);
  EXPECT_DOUBLE_EQ(s.accel_m_s2->x(), 0.5 * kG);
  EXPECT_FALSE(reader.next(s));
}

TEST(SampleLogReaderColumns, AnExplicitLayoutReadsByPositionWhateverTheNames) {
  TempDir dir;
  const auto path = dir.write("odd.csv", "a,b,c,d,e\n5,1,2,3,x\n6,4,5,6,y\n");
  const ColumnLayout layout = parse_column_layout("t:s,gx:dps,gy:dps,gz:dps");
  SampleLogReader reader(path, &layout);
  EXPECT_EQ(reader.columns_note(), "");
  ImuSample s;
  ASSERT_TRUE(reader.next(s));
  EXPECT_DOUBLE_EQ(s.t_s, 5.0);
  EXPECT_DOUBLE_EQ(s.gyro_rad_s.y(), 2.0 * kDeg);
  // More columns in the layout than in the file is an error naming both counts.
  const ColumnLayout wide = parse_column_layout("t,gx,gy,gz,ax,ay,az");
  try {
    SampleLogReader too_wide(path, &wide);
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(":1: --columns names 7 columns, the header has 5"),
              std::string::npos)
        << e.what();
  }
}

TEST(SampleLogReaderColumns, AnUnknownHeaderSaysWhatWasExpectedAndHowToSayIt) {
  TempDir dir;
  const auto path = dir.write("unknown.csv", "when,rx,ry,rz\n0,1,2,3\n");
  try {
    SampleLogReader reader(path);
    FAIL();
  } catch (const IoError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("unknown.csv:1: missing column \"t_s\""), std::string::npos) << what;
    EXPECT_NE(what.find("--columns"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace imutrack
