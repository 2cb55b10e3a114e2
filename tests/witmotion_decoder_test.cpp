// WitMotion: the real 0x61 stream with truncated frames, and 11-byte frame cycles.
#include <gtest/gtest.h>

#include <numbers>

#include "imutrack/drivers/protocols/witmotion.hpp"
#include "imutrack/tracker/euler_angles.hpp"
#include "support/decoder_harness.hpp"

namespace imutrack {
namespace {

using testing::CollectingSink;
using testing::hex_bytes;

constexpr double kDegToRad = std::numbers::pi / 180.0;

double euler_yaw_deg(const Eigen::Quaterniond& q) {
  return euler_angles_zyx(q).yaw_rad / kDegToRad;
}

TEST(WitMotionDecoder, RealStreamYieldsExactlyTheSixGoodFrames) {
  // ElettraSciComp/witmotion_IMU_ros#50: WT901BLECL5.0 at 115200 baud, with truncated frames at
  // offsets 60 and 124 and a partial frame at the end.
  const auto stream = testing::read_binary(testing::test_data("protocols/wit_issue50_stream.bin"));
  ASSERT_EQ(stream.size(), 138u);
  for (std::size_t chunk : {std::size_t{1}, std::size_t{2}, std::size_t{7}, stream.size()}) {
    witmotion::Decoder decoder;
    CollectingSink sink;
    testing::feed_in_chunks(decoder, stream, chunk, sink);
    ASSERT_EQ(sink.samples.size(), 6u) << "chunk " << chunk;
    // W1: acc (0.004883, 0.018066, 1.010742) g, gyro (-2.0752, 0.4272, 0) °/s.
    const ImuSample& w1 = sink.samples[0].imu;
    EXPECT_NEAR(w1.accel_m_s2->z(), 1.010742 * witmotion::kStandardGravity, 1e-5);
    EXPECT_NEAR(w1.gyro_rad_s.x(), -2.0752 * kDegToRad, 1e-5);
    EXPECT_NEAR(w1.gyro_rad_s.y(), 0.4272 * kDegToRad, 1e-5);
    // W4 (offset 64, right after the first truncated frame): gyro (1.2817, -0.4883, 0) °/s.
    EXPECT_NEAR(sink.samples[3].imu.gyro_rad_s.x(), 1.2817 * kDegToRad, 1e-5);
    EXPECT_NEAR(sink.samples[3].imu.accel_m_s2->z(), 1.014160 * witmotion::kStandardGravity, 1e-5);
    // Nothing decoded from the truncated frames (a wrong parse reads ay = 12.17 g there).
    for (const auto& s : sink.samples) EXPECT_LT(std::abs(s.imu.accel_m_s2->y()), 1.0);
  }
}

std::vector<std::uint8_t> frame(std::uint8_t type, std::int16_t a, std::int16_t b, std::int16_t c,
                                std::int16_t d) {
  std::vector<std::uint8_t> f{0x55, type};
  for (std::int16_t v : {a, b, c, d}) {
    f.push_back(static_cast<std::uint8_t>(v));
    f.push_back(static_cast<std::uint8_t>(static_cast<std::uint16_t>(v) >> 8));
  }
  unsigned sum = 0;
  for (auto x : f) sum += x;
  f.push_back(static_cast<std::uint8_t>(sum));
  return f;
}

TEST(WitMotionDecoder, ElevenByteCyclesBecomeOneSampleEachWithoutWaiting) {
  // The SDK's checksum rule on the constructed example: 55 51 00 00 00 00 00 08 28 0A → E0.
  EXPECT_EQ(frame(0x51, 0, 0, 0x0800, 0x0A28).back(), 0xE0);
  witmotion::Decoder decoder;
  CollectingSink sink;
  std::vector<std::size_t> after_cycle;
  for (int cycle = 0; cycle < 4; ++cycle) {
    for (auto& f : {frame(0x51, 0, 0, 2048, 2600),
                    frame(0x52, static_cast<std::int16_t>(cycle * 100), 0, -1638, 2600),
                    frame(0x53, 0, 0, 16384, 0)}) {
      decoder.feed(f, cycle * 0.01, sink);
    }
    after_cycle.push_back(sink.samples.size());
  }
  // The first cycle is learned when the second starts; from then on each cycle is out at once.
  EXPECT_EQ(after_cycle, (std::vector<std::size_t>{0, 2, 3, 4}));
  const ImuSample& s = sink.samples[1].imu;
  EXPECT_NEAR(s.accel_m_s2->z(), 1.0 * witmotion::kStandardGravity, 1e-12);
  EXPECT_NEAR(s.gyro_rad_s.x(), 100 / 32768.0 * 2000 * kDegToRad, 1e-12);
  EXPECT_NEAR(s.gyro_rad_s.z(), -1638 / 32768.0 * 2000 * kDegToRad, 1e-12);
  EXPECT_NEAR(euler_yaw_deg(*sink.samples[1].orientation), 90.0, 1e-9);
}

TEST(WitMotionDecoder, ACycleOfOneFrameTypeIsOutAtEachFrameOnceLearned) {
  // Only the rate output enabled: each 0x52 frame is a cycle. Its second frame shows that and
  // ends two cycles; no sample may stay behind after that.
  witmotion::Decoder decoder;
  CollectingSink sink;
  std::vector<std::size_t> after_frame;
  for (int k = 0; k < 5; ++k) {
    decoder.feed(frame(0x52, static_cast<std::int16_t>(k * 100), 0, 0, 2600), k * 0.01, sink);
    after_frame.push_back(sink.samples.size());
  }
  EXPECT_EQ(after_frame, (std::vector<std::size_t>{0, 2, 3, 4, 5}));
  ASSERT_EQ(sink.samples.size(), 5u);
  for (int k = 0; k < 5; ++k) {
    EXPECT_NEAR(sink.samples[k].imu.gyro_rad_s.x(), k * 100 / 32768.0 * 2000 * kDegToRad, 1e-12);
    EXPECT_EQ(sink.samples[k].frame_offset, 11u * k);
  }
  EXPECT_EQ(decoder.counters().samples, 5u);
}

TEST(WitMotionDecoder, TheMagnetometerFrameGivesTheFieldInCounts) {
  witmotion::Decoder decoder;
  CollectingSink sink;
  for (int cycle = 0; cycle < 3; ++cycle) {
    for (auto& f : {frame(0x51, 0, 0, 2048, 2600), frame(0x52, 10, 0, 0, 2600),
                    frame(0x54, 1200, -340, 2875, 0)}) {
      decoder.feed(f, cycle * 0.01, sink);
    }
  }
  ASSERT_GE(sink.samples.size(), 2u);
  ASSERT_TRUE(sink.samples[1].imu.mag_uT);
  EXPECT_EQ(*sink.samples[1].imu.mag_uT, Eigen::Vector3d(1200, -340, 2875));
  EXPECT_EQ(decoder.mag_unit(), "counts");  // the unit differs between models
}

TEST(WitMotionDecoder, RegisterRepliesAreValidButUnknown) {
  // W7: WT901BLECL datasheet §6.1.2.1, a register read reply (HX = 360, HY = 105, HZ = 122).
  witmotion::Decoder decoder;
  CollectingSink sink;
  decoder.feed(hex_bytes("55 71 3A 00 68 01 69 00 7A 00 00 00 00 00 00 00 00 00 00 00"), 0.0, sink);
  EXPECT_EQ(decoder.counters().frames, 1u);
  EXPECT_EQ(decoder.counters().unknown_messages, 1u);
  EXPECT_EQ(decoder.counters().bytes_skipped, 0u);
  EXPECT_TRUE(sink.samples.empty());
}

TEST(WitMotionDecoder, ABadChecksumLosesOnlyItsFrame) {
  auto bad = frame(0x52, 1, 2, 3, 0);
  bad[4] ^= 0x40;
  std::vector<std::uint8_t> stream;
  for (auto& f :
       {frame(0x51, 0, 0, 2048, 0), frame(0x52, 1, 2, 3, 0), frame(0x51, 0, 0, 2048, 0), bad,
        frame(0x51, 0, 0, 2048, 0), frame(0x52, 1, 2, 3, 0), frame(0x51, 0, 0, 2048, 0)}) {
    stream.insert(stream.end(), f.begin(), f.end());
  }
  witmotion::Decoder decoder;
  CollectingSink sink;
  testing::feed_in_chunks(decoder, stream, 5, sink);
  EXPECT_EQ(decoder.counters().checksum_errors, 1u);
  ASSERT_EQ(sink.samples.size(), 3u);
  EXPECT_FALSE(sink.samples[1].has_gyro);  // the cycle whose gyro frame was corrupted
  EXPECT_TRUE(sink.samples[2].has_gyro);
}

}  // namespace
}  // namespace imutrack
