// Raw captures: written and read back chunk for chunk, a crash's truncated tail, and the
// commands that use them (decode, replay --protocol, emulate, capture).
#include "imutrack/drivers/serial/raw_capture.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>

#include "imutrack/drivers/protocols/encoder.hpp"
#include "imutrack/logs/io_error.hpp"
#include "imutrack/logs/sample_log_reader.hpp"
#include "imutrack/logs/sample_log_writer.hpp"
#include "imutrack/replay/replay.hpp"
#include "support/clockless_stream.hpp"
#include "support/decoder_harness.hpp"
#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

namespace imutrack {
namespace {

using testing::TempDir;

// A WitMotion capture of a steady turn: 11-byte frames timed only by their receive times.
std::string witmotion_capture(const TempDir& dir, int samples, double rate_rad_s) {
  const auto path = dir.file("wit.imucap");
  CaptureWriter writer(path, {{"protocol", "witmotion"}});
  auto encoder = make_encoder("witmotion");
  for (int k = 0; k <= samples; ++k) {
    ImuSample s;
    s.gyro_rad_s = {0, 0, rate_rad_s};
    s.accel_m_s2 = Eigen::Vector3d(0, 0, 9.80665);
    std::vector<std::uint8_t> bytes;
    encoder->encode(s, bytes);
    writer.write(bytes, 100.0 + 0.01 * k);
  }
  writer.flush();
  return path;
}

TEST(RawCapture, ChunksAndTimesReadBackAsWritten) {
  TempDir dir;
  const auto path = dir.file("c.imucap");
  {
    CaptureWriter writer(path, {{"device", "/dev/ttyUSB0"}, {"protocol", "mip"}});
    writer.write(testing::hex_bytes("01 02 03"), 1.5);
    writer.write(testing::hex_bytes("04"), 2.25);
  }
  ASSERT_TRUE(is_raw_capture(path));
  FileByteSource source(path);
  EXPECT_TRUE(source.has_receive_times());
  ASSERT_EQ(source.metadata().size(), 2u);
  EXPECT_EQ(source.metadata()[1].second, "mip");
  std::uint8_t buf[16];
  ReadResult r = source.read(buf, 0);
  ASSERT_EQ(r.status, ReadResult::data);
  EXPECT_EQ(r.bytes, 3u);
  EXPECT_EQ(r.host_time_s, 1.5);
  r = source.read(buf, 0);
  EXPECT_EQ(r.bytes, 1u);
  EXPECT_EQ(r.host_time_s, 2.25);
  EXPECT_EQ(source.read(buf, 0).status, ReadResult::gone);
}

TEST(RawCapture, ATruncatedLastRecordIsIgnoredAndCounted) {
  TempDir dir;
  const auto path = witmotion_capture(dir, 50, 1.0);
  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 5);
  FileByteSource source(path);
  std::uint8_t buf[64];
  int records = 0;
  while (source.read(buf, 0).status == ReadResult::data) ++records;
  EXPECT_EQ(records, 50);
  EXPECT_EQ(source.truncated_tail_bytes(), 12u + 22u - 5u);  // record header + two frames, cut
}

TEST(RawCapture, ReplayDecodesItWithTheReceiveTimes) {
  TempDir dir;
  const double rate = 0.5;  // rad/s about z
  ReplayOptions options;
  options.log_path = witmotion_capture(dir, 200, rate);
  options.protocol = "witmotion";
  const ReplayReport report = run_replay(options);
  // Every cycle comes out: the first when the second starts, the rest as they complete.
  EXPECT_EQ(report.counters.samples, 201u);
  // 2 s at the rate as a WitMotion count represents it (2000 °/s full scale, int16).
  const double full_scale = 2000 * std::numbers::pi / 180;
  const double quantised = std::round(rate / full_scale * 32768) / 32768 * full_scale;
  EXPECT_NEAR(s3::rotation_angle(report.final_orientation), quantised * 2.0, 1e-9);
}

// Opening the capture at `path` fails with an error that contains `message`.
void expect_refused(const std::string& path, const std::string& message) {
  try {
    FileByteSource s(path);
    ADD_FAILURE() << path << " was read";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
  }
}

TEST(RawCapture, MalformedHeadersAreRefusedWithTheirLine) {
  TempDir dir;
  const auto path = dir.write("bad.imucap", std::string(kCaptureMagic) + "device /dev/x\n\n");
  expect_refused(path, path + ":2: expected a \"# key: value\"");
}

TEST(RawCapture, TheBaudRateIsReadAndAMalformedOneRefusedWithItsLine) {
  TempDir dir;
  const auto good = dir.file("good.imucap");
  CaptureWriter(good, {{"device", "/dev/ttyUSB0"}, {"baud", "230400"}}).flush();
  EXPECT_EQ(FileByteSource(good).baud(), 230400.0);
  EXPECT_EQ(FileByteSource(good).line_rate_baud(), 230400.0);
  const auto none = dir.file("none.imucap");
  CaptureWriter(none, {{"device", "/dev/ttyUSB0"}}).flush();
  EXPECT_EQ(FileByteSource(none).baud(), 0.0);
  // A USB CDC-ACM device's capture: the baud rate is recorded, but no UART paced its bytes.
  const auto cdc = dir.file("cdc.imucap");
  CaptureWriter(cdc, {{"device", "/dev/ttyACM0"}, {"baud", "115200"}, {"bytes_paced", "no"}})
      .flush();
  EXPECT_EQ(FileByteSource(cdc).baud(), 115200.0);
  EXPECT_EQ(FileByteSource(cdc).line_rate_baud(), 0.0);
  const auto unclear = dir.write(
      "unclear.imucap", std::string(kCaptureMagic) + "# baud: 9600\n# bytes_paced: maybe\n\n");
  expect_refused(unclear, unclear + ":3: bytes_paced: expected yes or no, got ");
  for (const char* value : {"fast", "-9600", "115200.5", ""}) {
    const auto bad = dir.write(
        "bad.imucap", std::string(kCaptureMagic) + "# device: /dev/x\n# baud: " + value + "\n\n");
    expect_refused(bad, bad + ":3: baud: expected a whole number of bits/s");
  }
}

// The 100 Hz text lines of the ascii stream through a simulated USB-serial adapter, recorded as
// `capture` records a port (a record a read, the line's baud rate in the header): `decode` times
// them by their bytes, within a millisecond of when each sample was taken; without the baud rate
// by the arrivals alone, late by most of a packet's wait.
TEST(DecodeCli, ACaptureWithItsBaudRateIsTimedByItsBytes) {
  TempDir dir;
  const testing::ClocklessStream stream{"ascii", false, 100.0, 115200.0};
  const auto sent = testing::clockless_stream_bytes(stream, 20.0);
  for (const bool with_baud : {true, false}) {
    const auto capture = dir.file(with_baud ? "with.imucap" : "without.imucap");
    {
      std::vector<std::pair<std::string, std::string>> metadata{{"protocol", "ascii"}};
      if (with_baud) metadata.emplace_back("baud", "115200");
      CaptureWriter writer(capture, metadata);
      std::size_t begin = 0;
      for (const auto& p : sent.packets) {
        writer.write(std::span(sent.bytes).subspan(begin, p.end_byte - begin), p.arrival_s);
        begin = p.end_byte;
      }
    }
    const auto out = dir.file(with_baud ? "with.csv" : "without.csv");
    const auto r = testing::run_imutrack("decode --protocol ascii " + capture + " -o " + out);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    SampleLogReader reader(out);
    std::vector<double> errors;  // s, after the first second
    std::size_t k = 0;
    for (ImuSample s; reader.next(s); ++k) {
      ASSERT_LT(k, sent.true_times_s.size());
      if (sent.true_times_s[k] - sent.true_times_s.front() >= 1.0)
        errors.push_back(s.t_s - sent.true_times_s[k]);
    }
    EXPECT_EQ(k, sent.true_times_s.size());
    std::sort(errors.begin(), errors.end());
    const double median = errors[errors.size() / 2];
    const double spread = std::max(median - errors.front(), errors.back() - median);
    if (with_baud) {
      EXPECT_LT(median, 0.5e-3);
      EXPECT_LT(spread, 1e-3);
    } else {
      EXPECT_GT(median, 2e-3);
    }
  }
}

TEST(DecodeCli, CaptureBecomesASampleLogAndPlainDumpsOfUntimedProtocolsAreRefused) {
  TempDir dir;
  const auto capture = witmotion_capture(dir, 20, 1.0);
  const auto out = dir.file("decoded.csv");
  auto r = testing::run_imutrack("decode --protocol witmotion " + capture + " -o " + out);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("decoded 21 samples"), std::string::npos) << r.err;
  const std::string log = testing::read_file(out);
  EXPECT_NE(log.find("t_s,gx,gy,gz,ax,ay,az\n100,"), std::string::npos) << log.substr(0, 200);

  const auto dump = testing::test_data("protocols/wit_issue50_stream.bin");
  r = testing::run_imutrack("decode --protocol witmotion " + dump);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("a plain dump has no receive times"), std::string::npos) << r.err;
  r = testing::run_imutrack("decode --protocol sbus " + dump);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown protocol \"sbus\""), std::string::npos) << r.err;
}

// A sample log of n samples at rate_hz: a steady turn, gravity on z.
std::string write_steady_log(const std::string& path, int n, double rate_hz) {
  SampleLogWriter writer(path, {.accel = true});
  for (int k = 0; k < n; ++k) {
    ImuSample s;
    s.t_s = k / rate_hz;
    s.gyro_rad_s = {0.1, 0.2, 0.3};
    s.accel_m_s2 = Eigen::Vector3d(0, 0, 9.8);
    writer.write(s);
  }
  writer.close();
  return path;
}

TEST(EmulateCli, PlaysALogThroughAPtyThatCaptureRecords) {
  TempDir dir;
  const auto log = write_steady_log(dir.file("steady.csv"), 100, 100.0);
  const auto link = dir.file("imu");
  const auto capture = dir.file("emulated.imucap");
  // The emulator in the background on a pty behind `link`, then capture reading that link.
  const std::string script =
      std::string(IMUTRACK_BINARY) + " emulate --protocol xsens --from " + log + " --link " + link +
      " --speed 2 >/dev/null 2>" + dir.file("emulate.err") + " & " +
      testing::shell_wait_for_file(link) + IMUTRACK_BINARY + " capture --device " + link + " -o " +
      capture + " --duration 1.0 --protocol xsens 2>" + dir.file("capture.err") + "; wait";
  ASSERT_EQ(testing::run_command(script).exit_code, 0);
  const auto d =
      testing::run_imutrack("decode --protocol xsens " + capture + " -o " + dir.file("back.csv"));
  EXPECT_EQ(d.exit_code, 0) << d.err;
  // The emulator starts sending before capture opens the link; what capture saw decodes cleanly.
  EXPECT_NE(d.err.find("0 checksum errors"), std::string::npos) << d.err;
  EXPECT_NE(d.err.find("decoded 100 samples"), std::string::npos) << d.err;
  EXPECT_NE(testing::read_file(dir.file("emulate.err")).find("emulated 100 samples"),
            std::string::npos);
}

// A sensor without a clock, behind a bursty adapter: capture then decode keeps every sample (timed
// by their chunk's arrival alone, all but one of each chunk would share a time and be dropped).
TEST(EmulateCli, ACaptureOfAClocklessSensorDecodesEverySample) {
  TempDir dir;
  const auto log = write_steady_log(dir.file("steady.csv"), 570, 285.0);  // 2 s
  const auto link = dir.file("imu");
  const auto capture = dir.file("wit.imucap");
  // capture opens the link as soon as the emulator has made it (the pty keeps what the emulator
  // wrote before).
  const std::string script =
      std::string(IMUTRACK_BINARY) + " emulate --protocol witmotion --from " + log + " --link " +
      link + " --adapter-latency 0.016 --adapter-baud 115200 --crystal-ppm 50 --jitter 0.0003 " +
      ">/dev/null 2>" + dir.file("emulate.err") + " & while [ ! -e " + link +
      " ]; do sleep 0.01; done; " + IMUTRACK_BINARY + " capture --device " + link + " -o " +
      capture + " --duration 3.0 --protocol witmotion 2>" + dir.file("capture.err") + "; wait";
  ASSERT_EQ(testing::run_command(script).exit_code, 0);
  const auto d = testing::run_imutrack("decode --protocol witmotion " + capture + " -o " +
                                       dir.file("back.csv"));
  EXPECT_EQ(d.exit_code, 0) << d.err;
  EXPECT_NE(d.err.find(", 0 out of order"), std::string::npos) << d.err;
  // Every sample played is decoded (two frames each: rate and specific force).
  EXPECT_NE(d.err.find("decoded 570 samples"), std::string::npos) << d.err;
  EXPECT_NE(d.err.find("1140 frames, 0 checksum errors"), std::string::npos) << d.err;
}

}  // namespace
}  // namespace imutrack
