// ASCII lines: MotionCal's Raw: lines (real, from a micro:bit) and user column lists.
#include <gtest/gtest.h>

#include <numbers>

#include "imutrack/drivers/protocols/ascii_lines.hpp"
#include "support/decoder_harness.hpp"

namespace imutrack {
namespace {

using testing::CollectingSink;

std::vector<std::uint8_t> text(std::string_view s) {
  return {s.begin(), s.end()};
}

TEST(AsciiDecoder, MotionCalRawLinesWithAnyTerminator) {
  // PaulStoffregen/MotionCal#20: a micro:bit v2 writing LF-terminated lines; CRLF and CR also work.
  ascii::Decoder decoder;
  CollectingSink sink;
  decoder.feed(text("Raw:0,0,0,0,0,0,-18,33,-217\nRaw:0,0,0,0,0,0,58,-55,-148\r\n"
                    "Raw:8192,0,-8192,16,-32,0,102,-195,-9\r"),
               3.0, sink);
  ASSERT_EQ(sink.samples.size(), 3u);
  EXPECT_NEAR(sink.samples[0].imu.mag_uT->x(), -1.8, 1e-12);
  EXPECT_NEAR(sink.samples[0].imu.mag_uT->z(), -21.7, 1e-12);
  const ImuSample& s = sink.samples[2].imu;
  EXPECT_NEAR(s.accel_m_s2->x(), 9.80665, 1e-12);
  EXPECT_NEAR(s.gyro_rad_s.x(), std::numbers::pi / 180.0, 1e-15);  // 16 counts = 1 °/s
  EXPECT_NEAR(s.gyro_rad_s.y(), -2 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_EQ(s.time_source, TimeSource::host);
  EXPECT_EQ(s.t_s, 3.0);
}

TEST(AsciiDecoder, ColumnListWithUnitsAndDeviceTime) {
  ascii::Decoder decoder("t:ms,gx:dps,gy:dps,gz:dps,_,ax:g,ay:g,az:g");
  CollectingSink sink;
  decoder.feed(text("1500 90 0 -45 21.5 0 0 1\n"
                    "1510;90;0;-45;21.5;0;0;1\n"
                    "a/g:\t1520\t90\t0\t-45\t21.5\t0\t0\t1\n"),
               0.0, sink);
  ASSERT_EQ(sink.samples.size(), 3u);
  EXPECT_EQ(sink.samples[0].imu.t_s, 1.5);
  EXPECT_EQ(sink.samples[0].imu.time_source, TimeSource::device);
  EXPECT_NEAR(sink.samples[1].imu.gyro_rad_s.x(), std::numbers::pi / 2, 1e-15);
  EXPECT_NEAR(sink.samples[2].imu.accel_m_s2->z(), 9.80665, 1e-15);
  EXPECT_NEAR(sink.samples[2].imu.t_s, 1.52, 1e-15);
}

TEST(AsciiDecoder, LinesThatDoNotFitAreCountedAndSkipped) {
  ascii::Decoder decoder("gx,gy,gz");
  CollectingSink sink;
  decoder.feed(text("1,2,3\n1,2\n1,2,3,4\n1,x,3\n1,2,oops\n4,5,6\n"), 0.0, sink);
  EXPECT_EQ(sink.samples.size(), 2u);
  EXPECT_EQ(decoder.counters().truncated_frames, 4u);
  // MinIMU-9 raw mode (DavidEGrayson/minimu9-ahrs#26): 9 whitespace-separated integers.
  ascii::Decoder minimu("mx,my,mz,ax,ay,az,gx,gy,gz");
  minimu.feed(text("   1552   -5487    3618    -2591    2925   -1362      249     -50     -11\n"),
              0.0, sink);
  ASSERT_EQ(sink.samples.size(), 3u);
  EXPECT_EQ(sink.samples[2].imu.gyro_rad_s.z(), -11.0);
}

TEST(AsciiDecoder, AMagnetometerInArbitraryUnitsSaysSo) {
  EXPECT_EQ(ascii::Decoder("t,gx,gy,gz,mx:arb,my:arb,mz:arb").mag_unit(), "arbitrary");
  EXPECT_EQ(ascii::Decoder("t,gx,gy,gz,mx:mG,my:mG,mz:mG").mag_unit(), "uT");  // converted
  EXPECT_EQ(ascii::Decoder().mag_unit(), "uT");  // motioncal: 0.1 µT counts, converted
}

TEST(AsciiDecoder, BadColumnListsAreRefusedWithTheirReason) {
  EXPECT_THROW(ascii::parse_layout("gx,gy"), std::invalid_argument);
  try {
    ascii::parse_layout("t:min,gx,gy,gz");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "column t: unit \"min\" is not one of s|ms|us|ns");
  }
  EXPECT_THROW(ascii::parse_layout("gx,gy,gz,speed"), std::invalid_argument);
}

}  // namespace
}  // namespace imutrack
