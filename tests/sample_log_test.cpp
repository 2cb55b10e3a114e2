#include <gtest/gtest.h>

#include <ostream>

#include <bit>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "imutrack/logs/csv_numbers.hpp"
#include "imutrack/logs/io_error.hpp"
#include "imutrack/logs/movement_segments.hpp"
#include "imutrack/logs/query_times_reader.hpp"
#include "imutrack/logs/sample_log_reader.hpp"
#include "imutrack/logs/sample_log_writer.hpp"
#include "imutrack/logs/truth_log_reader.hpp"
#include "support/temp_dir.hpp"

namespace imutrack {
namespace {

using testing::TempDir;

std::vector<ImuSample> read_all(const std::string& path) {
  SampleLogReader reader(path);
  std::vector<ImuSample> out;
  ImuSample s;
  while (reader.next(s)) out.push_back(s);
  return out;
}

// The diagnostic a reader throws for the given file.
std::string error_of(const std::string& path) {
  try {
    read_all(path);
  } catch (const IoError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SampleLog, ReadsTheHeaderOnlyFormatOfTheRecordings) {
  TempDir dir;
  const auto path = dir.write("a.csv",
                              "t_s,gx,gy,gz,ax,ay,az\n"
                              "0.000000,0.1,0.2,0.3,0,0,9.8\n"
                              "0.010000,-1e-3,+2,3.5e-1,0.5,nan,9.81\r\n");
  SampleLogReader reader(path);
  EXPECT_TRUE(reader.has_accel());
  EXPECT_FALSE(reader.has_mag());
  ImuSample s;
  ASSERT_TRUE(reader.next(s));
  ASSERT_TRUE(reader.next(s));
  EXPECT_EQ(s.t_s, 0.01);
  EXPECT_EQ(s.gyro_rad_s, Eigen::Vector3d(-1e-3, 2, 0.35));
  ASSERT_TRUE(s.accel_m_s2);
  EXPECT_TRUE(std::isnan(s.accel_m_s2->y()));
  EXPECT_FALSE(s.mag_uT);
  EXPECT_FALSE(reader.next(s));
}

TEST(SampleLog, WriteThenReadIsBitExactWithMetadataAndAnyColumnOrder) {
  TempDir dir;
  std::vector<ImuSample> samples(50);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    auto& s = samples[k];
    s.t_s = 0.1 * static_cast<double>(k) + 1.0 / 3.0;
    s.gyro_rad_s = Eigen::Vector3d(std::sin(k), std::cos(k) * 1e-7, -1e10 * static_cast<double>(k));
    s.accel_m_s2 = Eigen::Vector3d(1.0 / 7.0, -0.0, 9.80665);
    s.mag_uT = Eigen::Vector3d(20.5, -3.25, 41.0 + static_cast<double>(k));
  }
  const auto path = dir.file("log.csv");
  {
    SampleLogWriter writer(path, {.accel = true, .mag = true},
                           {{"device", "/dev/ttyUSB0"}, {"protocol", "xsens"}});
    for (const auto& s : samples) writer.write(s);
    writer.close();
  }
  SampleLogReader reader(path);
  ASSERT_EQ(reader.table().metadata().size(), 2u);
  EXPECT_EQ(reader.table().metadata()[0].first, "device");
  EXPECT_EQ(reader.table().metadata()[0].second, "/dev/ttyUSB0");
  const auto back = read_all(path);
  ASSERT_EQ(back.size(), samples.size());
  for (std::size_t k = 0; k < samples.size(); ++k) {
    EXPECT_EQ(back[k].t_s, samples[k].t_s);
    EXPECT_EQ(back[k].gyro_rad_s, samples[k].gyro_rad_s);
    EXPECT_EQ(*back[k].accel_m_s2, *samples[k].accel_m_s2);
    EXPECT_EQ(*back[k].mag_uT, *samples[k].mag_uT);
  }
  // Columns are found by name, in any order, with extra columns ignored.
  const auto shuffled = dir.write("s.csv", "temp_c,gz,t_s,gy,gx\n25,3,0.5,2,1\n");
  const auto one = read_all(shuffled);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].t_s, 0.5);
  EXPECT_EQ(one[0].gyro_rad_s, Eigen::Vector3d(1, 2, 3));
}

TEST(SampleLog, ReadsGzipTransparentlyWhateverTheName) {
  TempDir dir;
  std::string text = "# rate_hz: 1000\nt_s,gx,gy,gz\n";
  for (int k = 0; k < 100000; ++k) {
    text += std::to_string(k * 1e-3) + ",0.25,-0.5," + std::to_string(k) + "\n";
  }
  const auto plain = read_all(dir.write("p.csv", text));
  const auto gz = read_all(dir.write_gz("g.csv.gz", text));
  const auto gz_unnamed = read_all(dir.write_gz("g.csv", text));
  ASSERT_EQ(plain.size(), 100000u);
  ASSERT_EQ(gz.size(), plain.size());
  ASSERT_EQ(gz_unnamed.size(), plain.size());
  EXPECT_EQ(gz.back().gyro_rad_s, plain.back().gyro_rad_s);
  EXPECT_EQ(gz.back().t_s, plain.back().t_s);
}

struct MalformedCase {
  const char* name;
  const char* text;
  const char* expected;  // substring of the diagnostic, after "file:"
};

// Names the case in test listings (instead of a dump of its bytes).
void PrintTo(const MalformedCase& c, std::ostream* os) {
  *os << c.name;
}

class MalformedSampleLog : public ::testing::TestWithParam<MalformedCase> {};

TEST_P(MalformedSampleLog, IsRefusedWithFileLineAndColumn) {
  TempDir dir;
  const auto path = dir.write("bad.csv", GetParam().text);
  const std::string message = error_of(path);
  EXPECT_NE(message.find(path + ":"), std::string::npos) << message;
  EXPECT_NE(message.find(GetParam().expected), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
}

INSTANTIATE_TEST_SUITE_P(
    EveryCase, MalformedSampleLog,
    ::testing::Values(
        MalformedCase{"empty", "", "no header line: expected a sample log with columns t_s,gx"},
        MalformedCase{"only_metadata", "# a: b\n\n", "no header line"},
        MalformedCase{"no_header", "0.1,0.2,0.3,0.4\n", ":1: expected a header line"},
        MalformedCase{"missing_gz", "t_s,gx,gy\n0,1,2\n", ":1: missing column \"gz\""},
        MalformedCase{"missing_time", "gx,gy,gz\n1,2,3\n", "missing column \"t_s\""},
        MalformedCase{"partial_accel", "t_s,gx,gy,gz,ax,ay\n0,1,2,3,4,5\n",
                      "missing column \"az\""},
        MalformedCase{"duplicate_column", "t_s,gx,gy,gz,gx\n", "column \"gx\" appears twice"},
        MalformedCase{"non_number", "t_s,gx,gy,gz\n0,1,2,3\n0.1,1,abc,3\n",
                      ":3: column 3 (gy): expected a number, got \"abc\""},
        MalformedCase{"trailing_garbage", "t_s,gx,gy,gz\n0,1,2,3x\n",
                      ":2: column 4 (gz): expected a number, got \"3x\""},
        MalformedCase{"empty_field", "t_s,gx,gy,gz\n0,,2,3\n",
                      ":2: column 2 (gx): expected a number, got an empty field"},
        MalformedCase{"too_few_fields", "t_s,gx,gy,gz\n0,1,2\n", ":2: expected 4 fields"},
        MalformedCase{"too_many_fields", "t_s,gx,gy,gz\n0,1,2,3,4\n", ":2: expected 4 fields"},
        MalformedCase{"time_repeats", "t_s,gx,gy,gz\n0,1,2,3\n0.5,1,2,3\n0.5,1,2,3\n",
                      ":4: column 1 (t_s): time 0.5 s is not after the previous row's 0.5 s"},
        MalformedCase{"time_goes_back", "# k: v\nt_s,gx,gy,gz\n1,1,2,3\n0.9,1,2,3\n",
                      ":4: column 1 (t_s): time 0.9 s is not after"},
        MalformedCase{"time_nan", "t_s,gx,gy,gz\nnan,1,2,3\n",
                      ":2: column 1 (t_s): expected a finite time"}),
    [](const auto& test_case) { return std::string(test_case.param.name); });

TEST(SampleLog, MissingFileAndTruncatedGzipAreReported) {
  TempDir dir;
  EXPECT_NE(error_of(dir.file("none.csv")).find("none.csv: cannot open: No such file"),
            std::string::npos);
  std::string text = "t_s,gx,gy,gz\n";
  for (int k = 0; k < 20000; ++k) text += std::to_string(k) + ",1,2,3\n";
  const auto gz = dir.write_gz("cut.csv.gz", text);
  auto bytes = testing::read_file(gz);
  const auto cut = dir.write("cut2.csv.gz", bytes.substr(0, bytes.size() / 2));
  const std::string message = error_of(cut);
  EXPECT_NE(message.find("cut2.csv.gz:"), std::string::npos) << message;
  EXPECT_NE(message.find("read failed"), std::string::npos) << message;
}

// Bytes after the end of the gzip data that are not gzip (a damaged or appended file) were taken
// for the end of the file, and the log replayed with exit 0; several members are one stream.
TEST(SampleLog, BytesAfterTheGzipDataAreRefusedAndMembersFollowEachOther) {
  TempDir dir;
  std::string text = "t_s,gx,gy,gz\n";
  for (int k = 0; k < 3000; ++k) text += std::to_string(k) + ",1,2,3\n";
  const auto bytes = testing::read_file(dir.write_gz("log.csv.gz", text));
  const auto junk = dir.write("junk.csv.gz", bytes + "appended junk");
  const std::string message = error_of(junk);
  EXPECT_NE(message.find("junk.csv.gz:3002: bytes follow the end of its gzip data that are not "
                         "gzip"),
            std::string::npos)
      << message;
  std::string rows;
  for (int k = 3000; k < 3010; ++k) rows += std::to_string(k) + ",1,2,3\n";
  const auto more = testing::read_file(dir.write_gz("more.gz", rows));
  EXPECT_EQ(read_sample_log(dir.write("two.csv.gz", bytes + more)).size(), 3010u);
}

TEST(TruthLog, ReadsNanRowsAsInvalidAndRefusesNonUnitQuaternions) {
  TempDir dir;
  const auto path = dir.write("truth.csv",
                              "t_s,qw,qx,qy,qz\n0,nan,nan,nan,nan\n0.1,1,0,0,0\n"
                              "0.2,0.70710678,0,0.70710678,0\n");
  TruthLogReader truth(path);
  TruthSample row;
  ASSERT_TRUE(truth.next(row));
  EXPECT_FALSE(row.valid);
  ASSERT_TRUE(truth.next(row));
  EXPECT_TRUE(row.valid);
  ASSERT_TRUE(truth.next(row));
  EXPECT_NEAR(row.q.norm(), 1.0, 1e-15);
  EXPECT_FALSE(truth.next(row));

  const auto bad = dir.write("bad.csv", "t_s,qw,qx,qy,qz\n0,0.5,0,0,0\n");
  try {
    TruthLogReader r(bad);
    r.next(row);
    FAIL() << "accepted a quaternion of norm 0.5";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(":2: column 2 (qw): expected a unit quaternion"),
              std::string::npos)
        << e.what();
  }
}

TEST(MovementSegments, ReadsBroadsFormatAndRefusesEmptySegments) {
  TempDir dir;
  const auto segments = read_movement_segments(dir.write(
      "seg.csv", "start_idx,end_idx_excl,t_start_s,t_end_s\n11449,43729,40.0715,153.0515\n"));
  ASSERT_EQ(segments.size(), 1u);
  EXPECT_TRUE(segments[0].contains(40.0715));
  EXPECT_FALSE(segments[0].contains(153.0515));
  EXPECT_THROW(read_movement_segments(dir.write("bad.csv", "t_start_s,t_end_s\n5,4\n")), IoError);
}

TEST(QueryTimes, AllowRepeatsButNotDecrease) {
  TempDir dir;
  QueryTimesReader ok(dir.write("ok.csv", "t_s\n1\n1\n2\n"));
  double t;
  int n = 0;
  while (ok.next(t)) ++n;
  EXPECT_EQ(n, 3);
  QueryTimesReader bad(dir.write("bad.csv", "t_s\n2\n1\n"));
  EXPECT_TRUE(bad.next(t));
  EXPECT_THROW(bad.next(t), IoError);
}

TEST(NumberParse, AgreesBitForBitWithFromCharsInEveryFormat) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-30, 30);
  const char* formats[] = {"%.9g", "%.17g", "%.6f", "%.3e", "%.15g", "%.16g", "%g", "%+.4f"};
  char text[64];
  for (int i = 0; i < 200000; ++i) {
    const double x = std::ldexp(mantissa(rng), exponent(rng) * 3);
    std::snprintf(text, sizeof text, formats[i % 8], x);
    std::string_view field(text);
    double fast = 0.0, reference = 0.0;
    ASSERT_TRUE(parse_number(field, fast)) << text;
    if (field.front() == '+') field.remove_prefix(1);
    std::from_chars(field.data(), field.data() + field.size(), reference);
    ASSERT_EQ(std::bit_cast<std::uint64_t>(fast), std::bit_cast<std::uint64_t>(reference)) << text;
  }
  for (const char* bad : {"", "+", "-", ".", "1e", "1e+", "1.2.3", "0x10", "--1", "1 2", "e5"}) {
    double v;
    EXPECT_FALSE(parse_number(bad, v)) << bad;
  }
  double v;
  EXPECT_TRUE(parse_number("nan", v) && std::isnan(v));
  EXPECT_TRUE(parse_number("-inf", v) && v < 0 && std::isinf(v));
  EXPECT_TRUE(parse_number(".5", v) && v == 0.5);
}

TEST(NumberFormat, FixedDecimalsRoundAndFallBack) {
  char buf[64];
  const auto fixed = [&](double x, int d) { return std::string(buf, append_fixed(buf, x, d)); };
  EXPECT_EQ(fixed(0.0, 9), "0.000000000");
  EXPECT_EQ(fixed(-0.0123456789, 9), "-0.012345679");
  EXPECT_EQ(fixed(-1e-12, 9), "0.000000000");
  EXPECT_EQ(fixed(153.0515, 6), "153.051500");
  EXPECT_EQ(fixed(0.9999999996, 9), "1.000000000");
  EXPECT_EQ(fixed(12, 0), "12");
  EXPECT_EQ(fixed(std::numeric_limits<double>::quiet_NaN(), 9), "nan");
  EXPECT_EQ(fixed(-std::numeric_limits<double>::infinity(), 9), "-inf");
  EXPECT_EQ(fixed(1.5e12, 9), "1.5e+12");  // beyond the integer path: shortest form
  EXPECT_EQ(format_shortest(0.1), "0.1");
}

}  // namespace
}  // namespace imutrack
