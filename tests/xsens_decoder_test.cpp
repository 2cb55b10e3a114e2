// The Xsens MTData2 decoder against real device output: single annotated frames, three recordings
// with field-by-field golden decodes, and corrupted and split streams.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>

#include <numbers>
#include <optional>

#include "imutrack/drivers/protocols/xsens_mtdata2.hpp"
#include "imutrack/tracker/gyro_integrator.hpp"
#include "support/decoder_harness.hpp"

namespace imutrack {
namespace {

using testing::CollectingSink;
using testing::hex_bytes;

// X1: first message of einride/xsens-go testdata/1 (float32, no orientation).
constexpr const char* kX1 =
    "FA FF 36 62 10 20 02 A9 86 10 60 04 03 14 ED 53 10 10 0C 07 44 0B E0 07 E3 01 14 0D 2F 18 37 "
    "E0 20 04 01 80 00 07 40 20 0C BC 8E 54 66 C0 E8 2F 10 BF 9A D2 9E 40 10 0C B9 35 26 9F BD 94 "
    "99 30 BC 46 23 46 80 20 0C BB 42 5C 34 3B 10 68 DF 3A E1 C7 E5 80 30 10 3F 80 00 01 B7 78 C7 "
    "F0 37 38 D8 27 37 10 7F EE F7";
// X5: testdata/2 message 1, fixed 12.20.
constexpr const char* kX5 =
    "FA FF 36 6E 10 20 02 A9 EB 10 60 04 03 15 19 3E 10 10 0C 0E AC B6 C0 07 E3 01 14 0D 2F 19 37 "
    "E0 10 01 05 20 31 0C F9 C3 C6 08 FF FC 29 2D 0B 29 F1 10 40 21 0C 00 00 BB 67 FF 65 01 F0 FF "
    "E5 F2 87 40 11 0C 00 00 01 DC FF FE 73 39 FF FF BD 4F 80 21 0C FF FF FE E2 FF FF F3 0F FF FF "
    "ED 46 80 31 10 00 10 00 01 00 00 00 00 FF FF FF F0 FF FF FF E9 DB";
// X6: testdata/3 message 1, fixed 16.32.
constexpr const char* kX6 =
    "FA FF 36 8E 10 20 02 AA 4F 10 60 04 03 15 44 D2 10 10 0C 15 90 A1 40 07 E3 01 14 0D 2F 1A 37 "
    "E0 10 01 05 20 32 12 7A D5 00 00 FF 9C A4 68 31 80 FF FF DF A7 00 00 00 B1 40 22 12 07 0D 5E "
    "E8 00 00 52 87 30 00 FF F6 59 CC 80 00 FF FE 40 12 12 00 11 F7 E6 00 00 E7 39 AD C0 FF FF FB "
    "C7 20 50 FF FF 80 22 12 00 28 8D 69 00 00 FF 6C 6B 02 FF FF FF 8E A4 DB FF FF 80 32 18 00 00 "
    "00 01 00 01 00 00 33 E8 00 00 FF FF 43 18 FF FF FF FF 6E E8 FF FF 3F";
// X7: Scottapotamas/xsens-mti test_parse_mdata2_quat_minimal (MTi-300), quaternion, no gyro.
constexpr const char* kX7 =
    "FA FF 36 26 10 20 02 46 82 10 60 04 01 C4 FC 3E 20 10 10 3F 71 CE 6C BE A5 6B CF 3C 61 3B D8 "
    "BD 69 1D 25 E0 20 04 00 40 00 03 12";
// X8: test_parse_mdata2_shake_clipping (MTi-300 being shaken, ~10 rad/s).
constexpr const char* kX8 =
    "FA FF 36 8B 10 20 02 FB 85 10 60 04 01 A4 98 DE 20 10 10 3F 2A 14 63 BE D7 EF A7 3C DE E5 08 "
    "3F 1D CE C9 40 20 0C C1 F2 46 C3 C1 EC E0 76 C2 8F 85 3F 40 10 0C BD 93 2C CC BD 92 0A 16 BE "
    "3A 6E EC 40 30 0C 42 51 94 64 C2 7B 5A 5A C1 CC C0 AE 80 20 0C 40 85 4D 6D C1 25 55 9E C0 90 "
    "8E 1F 80 30 10 3F 7F F8 98 3B AA 9E E5 BC 53 9E C0 BB B9 06 0C C0 20 0C 3E DC 74 39 BE 75 2B "
    "48 3F AF 9A 3F 30 10 04 00 01 86 DE E0 20 04 00 48 14 01 8E";
// X10: test_parse_mdata2_number_formats: FP12.20 Euler, FP16.32 DeltaQ, float64 mag.
constexpr const char* kX10 =
    "FA FF 36 51 10 20 02 3B DD 20 31 0C FF F0 47 35 FF FD C8 86 07 3B 35 C8 80 32 18 00 00 00 01 "
    "00 01 FF E3 E0 C4 FF FF FF EC 25 95 FF FF FF F4 64 E8 FF FF C0 23 18 3F EA AE 0F C0 00 00 00 "
    "BF DB C9 A7 60 00 00 00 3F F9 E2 06 20 00 00 00 08 10 04 41 DB 80 00 AC";

std::vector<DeviceSample> decode(std::string_view hex) {
  xsens::Decoder decoder;
  CollectingSink sink;
  const auto bytes = hex_bytes(hex);
  decoder.feed(bytes, 0.0, sink);
  EXPECT_EQ(decoder.counters().checksum_errors, 0u);
  EXPECT_EQ(decoder.counters().bytes_skipped, 0u);
  return sink.samples;
}

TEST(XsensDecoder, Float32FrameMatchesItsGoldenDecode) {
  const auto s = decode(kX1);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(*s[0].packet_counter, 43398u);
  EXPECT_EQ(*s[0].device_ticks, 51703123u);
  EXPECT_EQ(s[0].imu.time_source, TimeSource::device);
  EXPECT_DOUBLE_EQ(s[0].imu.t_s, 5170.3123);
  ASSERT_TRUE(s[0].has_gyro);
  EXPECT_EQ(s[0].imu.gyro_rad_s,
            Eigen::Vector3d(-0.0029657008126378059, 0.0022035164292901754, 0.0017225710907950997));
  EXPECT_EQ(*s[0].imu.accel_m_s2,
            Eigen::Vector3d(-0.017374228686094284, -7.2557449340820312, -1.209552526473999));
  EXPECT_EQ(s[0].delta_q->coeffs(),
            Eigen::Quaterniond(1.0000001192092896, -1.4828503481112421e-05, 1.101758152799448e-05,
                               8.6128547991393134e-06)
                .coeffs());
  EXPECT_EQ(*s[0].delta_v_m_s,
            Eigen::Vector3d(-0.00017275892605539411, -0.072557806968688965, -0.012093370780348778));
}

TEST(XsensDecoder, FixedPointFormatsMatchTheirGoldenDecodes) {
  const auto a = decode(kX5);  // fixed 12.20
  ASSERT_EQ(a.size(), 1u);
  EXPECT_EQ(a[0].imu.gyro_rad_s, Eigen::Vector3d(-0.0002727508544921875, -0.0031595230102539062,
                                                 -0.0045719146728515625));
  EXPECT_EQ(a[0].delta_q->w(), 1.0000009536743164);
  const auto b = decode(kX6);  // fixed 16.32
  ASSERT_EQ(b.size(), 1u);
  EXPECT_DOUBLE_EQ(b[0].imu.gyro_rad_s.x(), 0.00061878026463091373);
  EXPECT_DOUBLE_EQ(b[0].imu.gyro_rad_s.y(), -0.0022519226185977459);
  EXPECT_DOUBLE_EQ(b[0].imu.gyro_rad_s.z(), -0.0017296758014708757);
  EXPECT_DOUBLE_EQ(b[0].imu.accel_m_s2->y(), -9.6776247024536133);
  EXPECT_DOUBLE_EQ(b[0].delta_q->w(), 1.0000000002328306);
  EXPECT_EQ(*b[0].packet_counter, 43599u);
  const auto c = decode(kX10);  // FP16.32 DeltaQ beside a float64 field
  ASSERT_EQ(c.size(), 1u);
  EXPECT_FALSE(c[0].has_gyro);
  EXPECT_DOUBLE_EQ(c[0].delta_q->x(), -0.00042910780757665634);
  // MagneticField, in Xsens' arbitrary units (about 1 where it was calibrated).
  ASSERT_TRUE(c[0].imu.mag_uT);
  EXPECT_EQ(*c[0].imu.mag_uT,
            Eigen::Vector3d(0.8337477445602417, -0.4341829717159271, 1.617681622505188));
  EXPECT_EQ(xsens::Decoder().mag_unit(), "arbitrary");
  EXPECT_EQ(c[0].imu.time_source, TimeSource::host);  // no SampleTimeFine in this frame
}

TEST(XsensDecoder, FramesWithoutRateOfTurnCarryNoGyro) {
  const auto q = decode(kX7);
  ASSERT_EQ(q.size(), 1u);
  EXPECT_FALSE(q[0].has_gyro);
  EXPECT_EQ(*q[0].packet_counter, 18050u);
  EXPECT_EQ(*q[0].device_ticks, 29686846u);
  EXPECT_NEAR(q[0].orientation->w(), 0.94455600, 1e-8);
  const auto shake = decode(kX8);
  ASSERT_TRUE(shake[0].has_gyro);
  EXPECT_DOUBLE_EQ(shake[0].imu.gyro_rad_s.y(), -10.333402633666992);
}

// X9: test_parse_mdata2_full, an MTi-300 at rest; then the 16 real MTi-300 test packets.
TEST(XsensDecoder, FullPacketAtRestAndTheMti300TestPackets) {
  const auto full = decode(
      "FA FF 36 92 10 20 02 91 8D 10 60 04 01 36 3F A6 20 10 10 3F 35 E0 42 3F 31 CD 15 BD 9F 49 "
      "DB BD A9 38 CF 40 20 0C BD 63 5A 90 41 1D 08 D4 3E 5F AA 50 40 10 0C B9 11 68 00 3C C9 01 "
      "00 3A 0F 7D 00 40 30 0C BC 3B 29 80 3C 35 FC 00 3C A4 6E 00 80 20 0C 3C AE A2 41 BB 56 D8 "
      "00 BA D5 AC 01 80 30 10 3F 80 00 00 37 DF 88 01 B6 89 80 00 B6 08 C0 00 C0 20 0C BE FB FB "
      "F2 3F 33 C4 85 BF A0 A2 C1 08 10 04 42 16 80 00 30 10 04 00 01 86 E1 E0 20 04 00 40 00 03 "
      "DD");
  ASSERT_EQ(full.size(), 1u);
  EXPECT_EQ(*full[0].packet_counter, 37261u);
  EXPECT_DOUBLE_EQ(full[0].imu.gyro_rad_s.x(), 0.021317603066563606);
  EXPECT_DOUBLE_EQ(full[0].imu.accel_m_s2->y(), 9.8146553039550781);
  EXPECT_DOUBLE_EQ(full[0].orientation->w(), 0.71045315265655518);

  const auto packets =
      testing::read_binary(testing::test_data("protocols/xsens-mti_test_packets_concat.bin"));
  xsens::Decoder decoder;
  CollectingSink sink;
  testing::feed_in_chunks(decoder, packets, 13, sink);
  EXPECT_EQ(decoder.counters().frames, 16u);
  EXPECT_EQ(decoder.counters().checksum_errors, 0u);
  EXPECT_EQ(decoder.counters().bytes_skipped, 0u);
  EXPECT_EQ(decoder.counters().frames, sink.samples.size() + decoder.counters().unknown_messages);
}

TEST(XsensDecoder, ControlMessagesAreValidButUnknown) {
  xsens::Decoder decoder;
  CollectingSink sink;
  for (const char* hex : {"FA FF 30 00 D1", "FA FF 42 01 04 BA", "FA FF 31 00 D0",
                          "FA FF C1 08 10 20 FF FF 10 60 FF FF 9C"}) {
    decoder.feed(hex_bytes(hex), 0.0, sink);
  }
  EXPECT_EQ(decoder.counters().frames, 4u);
  EXPECT_EQ(decoder.counters().unknown_messages, 4u);
  EXPECT_TRUE(sink.samples.empty());
  EXPECT_EQ(xsens::checksum_for(hex_bytes("FF 30 00").data(), 3), 0xD1);
}

// The golden files print one block per message: "Name(format):" then indented values.
using GoldenMessage = std::map<std::string, std::vector<double>>;

std::vector<GoldenMessage> read_golden(const std::string& path) {
  std::ifstream in(path);
  std::vector<GoldenMessage> messages(1);
  std::string line, key;
  while (std::getline(in, line)) {
    if (line.empty()) {
      if (!messages.back().empty()) messages.emplace_back();
      continue;
    }
    if (line[0] != ' ') {
      key = line.substr(0, line.find_first_of("(:"));
      messages.back()[key];
      continue;
    }
    const auto colon = line.find(':');
    const std::string number = colon == std::string::npos ? line : line.substr(colon + 1);
    if (key == "UTCTime" || key.rfind("Status", 0) == 0) continue;  // not numbers we compare
    messages.back()[key].push_back(std::stod(number));
  }
  if (messages.back().empty()) messages.pop_back();
  return messages;
}

class XsensRecording : public ::testing::TestWithParam<int> {};

TEST_P(XsensRecording, EveryMessageMatchesTheGoldenDecodeFieldByField) {
  const std::string base =
      testing::test_data("protocols/xsens-go_testdata_" + std::to_string(GetParam()) + "_output");
  const auto bytes = testing::read_binary(base + ".bin");
  const auto golden = read_golden(base + ".golden");
  ASSERT_EQ(golden.size(), 100u);

  xsens::Decoder decoder;
  CollectingSink sink;
  decoder.feed(bytes, 0.0, sink);
  EXPECT_EQ(decoder.counters().checksum_errors, 0u);
  EXPECT_EQ(decoder.counters().bytes_skipped, 0u);
  ASSERT_EQ(sink.samples.size(), golden.size());

  int with_gyro = 0;
  for (std::size_t i = 0; i < golden.size(); ++i) {
    const GoldenMessage& g = golden[i];
    const DeviceSample& s = sink.samples[i];
    SCOPED_TRACE("message " + std::to_string(i));
    EXPECT_EQ(*s.packet_counter, static_cast<std::uint64_t>(g.at("PacketCounter")[0]));
    EXPECT_EQ(*s.device_ticks, static_cast<std::uint64_t>(g.at("SampleTimeFine")[0]));
    ASSERT_EQ(s.has_gyro, g.count("RateOfTurn") == 1);
    if (!s.has_gyro) continue;
    ++with_gyro;
    // Decimal text of the same binary values: equal to the last bit for float32 and fixed 12.20,
    // to rounding of the printed digits for fixed 16.32.
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(s.imu.gyro_rad_s[k], g.at("RateOfTurn")[k], 1e-15);
      EXPECT_NEAR((*s.imu.accel_m_s2)[k], g.at("Acceleration")[k], 1e-13);
      EXPECT_NEAR((*s.delta_v_m_s)[k], g.at("DeltaV")[k], 1e-15);
    }
    const auto& dq = g.at("DeltaQ");
    EXPECT_NEAR(s.delta_q->w(), dq[0], 1e-15);
    EXPECT_NEAR(s.delta_q->x(), dq[1], 1e-15);
    EXPECT_NEAR(s.delta_q->y(), dq[2], 1e-15);
    EXPECT_NEAR(s.delta_q->z(), dq[3], 1e-15);
  }
  EXPECT_EQ(with_gyro, 96);
}

INSTANTIATE_TEST_SUITE_P(Float32AndFixedPoint, XsensRecording, ::testing::Values(1, 2, 3));

TEST(XsensDecoder, EverySplitOfAFrameDecodesTheSame) {
  const auto frame = hex_bytes(kX1);
  for (std::size_t cut = 1; cut < frame.size(); ++cut) {
    xsens::Decoder decoder;
    CollectingSink sink;
    decoder.feed(std::span(frame).first(cut), 0.0, sink);
    EXPECT_TRUE(sink.samples.empty()) << cut;
    decoder.feed(std::span(frame).subspan(cut), 0.0, sink);
    ASSERT_EQ(sink.samples.size(), 1u) << cut;
    EXPECT_EQ(*sink.samples[0].packet_counter, 43398u);
  }
  // One byte at a time, the whole of a recording.
  const auto bytes =
      testing::read_binary(testing::test_data("protocols/xsens-go_testdata_1_output.bin"));
  xsens::Decoder decoder;
  CollectingSink sink;
  testing::feed_in_chunks(decoder, bytes, 1, sink);
  EXPECT_EQ(sink.samples.size(), 100u);
}

// The checksum makes the bytes after the preamble sum to 0 mod 256: any one byte changed after
// the preamble (in the bus id, message id, length, payload or the checksum itself) must cost the
// frame, never turn into a sample. A checksum that accepted anything would let each through.
TEST(XsensDecoder, EveryByteChangedAfterThePreambleCostsTheFrame) {
  const auto good = hex_bytes(kX1);
  for (std::size_t k = 1; k < good.size(); ++k) {
    for (const std::uint8_t flip : {0x01, 0x80}) {
      auto frame = good;
      frame[k] ^= flip;
      xsens::Decoder decoder;
      CollectingSink sink;
      decoder.feed(frame, 0.0, sink);
      EXPECT_TRUE(sink.samples.empty()) << "byte " << k << " flipped by " << int{flip};
      EXPECT_EQ(decoder.counters().frames, 0u) << "byte " << k;
    }
  }
  EXPECT_EQ(decode(kX1).size(), 1u);  // the unchanged frame decodes
}

TEST(XsensDecoder, ResynchronisesAfterGarbageAndCorruption) {
  std::vector<std::uint8_t> stream = hex_bytes("00 FA 13 FA FA FF");  // garbage and false syncs
  const auto good = hex_bytes(kX1);
  auto corrupted = hex_bytes(kX5);
  corrupted[40] ^= 0x55;  // breaks the checksum
  stream.insert(stream.end(), corrupted.begin(), corrupted.end());
  stream.insert(stream.end(), good.begin(), good.end());
  // A frame whose extended length is over the cap, then the good frame again.
  for (std::uint8_t b : hex_bytes("FA FF 36 FF FF FF")) stream.push_back(b);
  stream.insert(stream.end(), good.begin(), good.end());
  stream.push_back(0xFA);  // trailing partial sync

  xsens::Decoder decoder;
  CollectingSink sink;
  testing::feed_in_chunks(decoder, stream, 7, sink);
  ASSERT_EQ(sink.samples.size(), 2u);
  EXPECT_EQ(*sink.samples[0].packet_counter, 43398u);
  EXPECT_EQ(decoder.counters().checksum_errors, 1u);
  EXPECT_GE(decoder.counters().truncated_frames, 1u);
  EXPECT_EQ(decoder.counters().frames, 2u);
  // Every byte is either in a decoded frame, skipped, or (the last 0xFA) still waiting.
  EXPECT_EQ(decoder.counters().bytes_skipped + 2 * good.size() + 1, stream.size());
}

TEST(XsensDecoder, WrapsOfTheDeviceCountersAreUnrolled) {
  // Two frames with PacketCounter 65535 → 0 and SampleTimeFine 2^32 − 50 → 50.
  const auto frame = [](std::uint16_t counter, std::uint32_t ticks) {
    std::vector<std::uint8_t> f{0xFA, 0xFF, 0x36, 12, 0x10, 0x20, 2, 0,
                                0,    0x10, 0x60, 4,  0,    0,    0, 0};
    f[7] = static_cast<std::uint8_t>(counter >> 8);
    f[8] = static_cast<std::uint8_t>(counter);
    for (int i = 0; i < 4; ++i) f[12 + i] = static_cast<std::uint8_t>(ticks >> (24 - 8 * i));
    f.push_back(xsens::checksum_for(f.data() + 1, f.size() - 1));
    return f;
  };
  xsens::Decoder decoder;
  CollectingSink sink;
  decoder.feed(frame(65535, 4294967246u), 0.0, sink);
  decoder.feed(frame(0, 50u), 0.0, sink);
  ASSERT_EQ(sink.samples.size(), 2u);
  EXPECT_EQ(*sink.samples[1].packet_counter, 65536u);
  EXPECT_EQ(*sink.samples[1].device_ticks, 4294967296u + 50u);
  EXPECT_NEAR(sink.samples[1].imu.t_s - sink.samples[0].imu.t_s, 0.01, 1e-9);
}

}  // namespace
}  // namespace imutrack

namespace imutrack {
namespace {

// The device integrates internally at a higher rate and outputs DeltaQ, the orientation increment
// over each output interval. Integrating its RateOfTurn samples with our exp map over the same
// packets (Δt from SampleTimeFine) must agree with the product of the DeltaQs to within what a
// 100 Hz rate output cannot capture of the motion between samples.
class XsensDeltaQ : public ::testing::TestWithParam<int> {};

TEST_P(XsensDeltaQ, IntegratedRateOfTurnAgreesWithTheDevicesOwnIncrements) {
  const auto bytes = testing::read_binary(testing::test_data(
      "protocols/xsens-go_testdata_" + std::to_string(GetParam()) + "_output.bin"));
  xsens::Decoder decoder;
  testing::CollectingSink sink;
  decoder.feed(bytes, 0.0, sink);
  GyroIntegrator ours;
  Eigen::Quaterniond device = Eigen::Quaterniond::Identity();
  std::optional<double> previous_t;
  double first_t = 0.0, last_t = 0.0;
  int intervals = 0;
  for (const DeviceSample& s : sink.samples) {
    if (!s.has_gyro || !s.delta_q) continue;
    if (previous_t && s.imu.t_s > *previous_t) {
      ours.step(s.imu.gyro_rad_s, s.imu.t_s - *previous_t);
      device = (device * s.delta_q->normalized()).normalized();
      last_t = s.imu.t_s;
      ++intervals;
    } else if (!previous_t) {
      first_t = s.imu.t_s;
    }
    previous_t = s.imu.t_s;
  }
  const double minutes = (last_t - first_t) / 60.0;
  const double difference_deg =
      s3::rotation_angle(ours.orientation(), device) * 180 / std::numbers::pi;
  std::printf(
      "xsens recording %d: %d intervals over %.2f s, device turned %.4f deg, ours vs "
      "DeltaQ %.2e deg = %.2e deg/min\n",
      GetParam(), intervals, minutes * 60, s3::rotation_angle(device) * 180 / std::numbers::pi,
      difference_deg, difference_deg / minutes);
  ASSERT_GT(intervals, 90);
  // Recording 2 sends DeltaQ in fixed 12.20: each increment is quantised to 2⁻²⁰ per component.
  // The difference (0.011° over 95 increments) is more than rounding would give (0.009°) and less
  // than truncation's bound, one full step per component, 2·√3·2⁻²⁰ rad per increment (0.018°): the
  // device apparently truncates. Recordings 1 (float32) and 3 (fixed 16.32) carry DeltaQ to 1e-7 or
  // better, and agree to 1e-4° or better.
  const double format_bound_deg =
      GetParam() == 2
          ? intervals * 2 * std::sqrt(3.0) * std::ldexp(1.0, -20) * 180 / std::numbers::pi
          : 1e-4;
  EXPECT_LT(difference_deg, format_bound_deg);
}

INSTANTIATE_TEST_SUITE_P(Recordings, XsensDeltaQ, ::testing::Values(1, 2, 3));

}  // namespace
}  // namespace imutrack
