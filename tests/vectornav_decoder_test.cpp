// VectorNav binary and ASCII against the vendor library's and the manual's vectors.
#include <gtest/gtest.h>

#include <string>

#include "imutrack/drivers/protocols/encoder.hpp"
#include "imutrack/drivers/protocols/vectornav.hpp"
#include "support/decoder_harness.hpp"

namespace imutrack {
namespace {

using testing::CollectingSink;
using testing::hex_bytes;

std::vector<std::uint8_t> text(std::string_view s) {
  return {s.begin(), s.end()};
}

TEST(VectorNavDecoder, ChecksumsMatchTheirReferences) {
  const auto digits = text("123456789");
  EXPECT_EQ(vectornav::crc16(digits.data(), digits.size()), 0x31C3);
  const auto case1 = hex_bytes("01 08 00 93 50 2E 42 83 3E F1 3F 48 B5 04 BB");  // UM001 case 1
  EXPECT_EQ(vectornav::crc16(case1.data(), case1.size()), 0x9288);
  const auto wrg = text("VNWRG,07,2");
  EXPECT_EQ(vectornav::xor8(wrg.data(), wrg.size()), 0x6F);
}

TEST(VectorNavDecoder, AsciiYmrImuAndQmrBecomeSamples) {
  vectornav::Decoder decoder;
  CollectingSink sink;
  // VA1 (vendor library mock), VA3 (osgar VN-100 test), then a $VNQMR of VA4's values.
  decoder.feed(text("$VNYMR,+100.949,-007.330,+000.715,-00.0049,-00.2449,+00.5397,-01.258,-00.100,"
                    "-09.701,-00.000018,+00.001122,-00.000551*69\r\n"
                    "$VNYMR,-095.878,+008.933,-009.419,+00.1785,+00.1474,+00.5479,+00.252,-03.706,"
                    "-03.874,-01.012502,-00.234810,+00.247165*66\r\n"),
               12.5, sink);
  ASSERT_EQ(sink.samples.size(), 2u);
  const ImuSample& a = sink.samples[0].imu;
  EXPECT_EQ(a.gyro_rad_s, Eigen::Vector3d(-0.000018, 0.001122, -0.000551));
  EXPECT_EQ(*a.accel_m_s2, Eigen::Vector3d(-1.258, -0.100, -9.701));
  EXPECT_NEAR(a.mag_uT->y(), -24.49, 1e-12);
  EXPECT_EQ(a.t_s, 12.5);
  EXPECT_EQ(a.time_source, TimeSource::host);
  EXPECT_EQ(sink.samples[1].imu.gyro_rad_s.x(), -1.012502);
  EXPECT_EQ(decoder.counters().checksum_errors, 0u);
}

TEST(VectorNavDecoder, TheEmulatorsVnimuRecordsDecodeToTheirSample) {
  ImuSample s;
  s.gyro_rad_s = {0.123456, -2.5, 0.000042};
  s.accel_m_s2 = Eigen::Vector3d(-0.12, 9.81, -19.6);
  s.mag_uT = Eigen::Vector3d(21.5, -4.25, 40.0);
  std::vector<std::uint8_t> bytes;
  const auto encoder = make_encoder("vectornav", DecoderOptions{.vectornav_ascii = true});
  encoder->encode(s, bytes);
  encoder->encode(s, bytes);
  EXPECT_EQ(bytes.front(), '$');
  EXPECT_LT(bytes.size(), 2u * 120u);  // about 110 bytes a record
  vectornav::Decoder decoder;
  CollectingSink sink;
  decoder.feed(bytes, 3.0, sink);
  ASSERT_EQ(sink.samples.size(), 2u);
  EXPECT_EQ(decoder.counters().checksum_errors, 0u);
  const ImuSample& got = sink.samples[1].imu;
  EXPECT_TRUE(got.gyro_rad_s.isApprox(s.gyro_rad_s, 1e-6));
  EXPECT_LT((*got.accel_m_s2 - *s.accel_m_s2).norm(), 1e-3);
  EXPECT_LT((*got.mag_uT - *s.mag_uT).norm(), 0.01);  // 1e-4 G
  EXPECT_EQ(got.time_source, TimeSource::host);       // no device time in ASCII
}

TEST(VectorNavDecoder, RegisterRepliesAreValidButUnknown) {
  vectornav::Decoder decoder;
  CollectingSink sink;
  for (const char* line :
       {"$VNRRG,27,+006.380,+000.023,-001.953,+1.0640,-0.2531,+3.0614,+00.005,+00.344,-09.758,"
        "-0.001222,-0.000450,-0.001218*4F\r\n",
        "$VNRRG,8,+006.271,+000.031,-002.000*66\r\n", "$VNRRG,01,VN-200T-CR*31\r\n",
        "$VNWRG,07,2*6F\r\n", "$VNERR,12*72\r\n", "$VNRRG,35,1,1,1,1*75\r\n",
        "$VNWRG,35,1,0,1,1*71\r\n",
        // VA4: a VN-300's reply in $VNQMR's layout (Safran VersaSync manual, table 5-5).
        "$VNRRG,15,-0.017057,-0.000767,+0.056534,+0.998255,+1.0670,-0.2568,+3.0696,-00.019,"
        "+00.320,-09.802,-0.002801,-0.001186,-0.001582*65\r\n"}) {
    decoder.feed(text(line), 0.0, sink);
  }
  EXPECT_EQ(decoder.counters().frames, 8u);
  EXPECT_EQ(decoder.counters().unknown_messages, 8u);
  EXPECT_EQ(decoder.counters().checksum_errors, 0u);
  EXPECT_TRUE(sink.samples.empty());
}

TEST(VectorNavDecoder, RejectsTheManualsErratumFramesAndTheChecksumBypass) {
  vectornav::Decoder decoder;
  CollectingSink sink;
  // VA7: UM001 §6.1.1 as rendered, checksum 5B where the bytes give 5A.
  decoder.feed(text("$VNRRG,54,-02.0841,+00.6045,+02.8911,+00.381,-00.154,-09.657,-00.005683,"
                    "+00.00.21.6,+00099.761*5B\r\n"),
               0.0, sink);
  // VB3: UM001 example case 2 as printed; its CRC does not verify.
  decoder.feed(hex_bytes("FA 05 08 00 01 00 A4 15 02 42 4D DF EB 3F F6 1A 36 BE BF 2D A4 41 A8 3A"),
               0.0, sink);
  // "*XX" skips the checksum: commands may use it, sensor output must not.
  decoder.feed(text("$VNYMR,1,2,3,4,5,6,7,8,9,10,11,12*XX\r\n"), 0.0, sink);
  EXPECT_TRUE(sink.samples.empty());
  EXPECT_EQ(decoder.counters().frames, 0u);
  EXPECT_EQ(decoder.counters().checksum_errors, 3u);
}

TEST(VectorNavDecoder, BinaryTimeStartupAndAttitude) {
  vectornav::Decoder decoder;
  CollectingSink sink;
  // VB1: vendor library mock, TimeStartup + YawPitchRoll; VB2: UM001 case 1, YawPitchRoll only.
  decoder.feed(hex_bytes("FA 01 09 00 70 05 00 03 0A 00 00 00 48 0E 2C 42 08 4C 37 C1 10 38 8B C2 "
                         "D4 CB FA 01 08 00 93 50 2E 42 83 3E F1 3F 48 B5 04 BB 92 88"),
               0.0, sink);
  ASSERT_EQ(sink.samples.size(), 2u);
  EXPECT_EQ(*sink.samples[0].device_ticks, 43000006000u);
  EXPECT_EQ(sink.samples[0].imu.time_source, TimeSource::device);
  EXPECT_DOUBLE_EQ(sink.samples[0].imu.t_s, 43.000006);
  EXPECT_FALSE(sink.samples[0].has_gyro);  // attitude only: no rate to integrate
  EXPECT_EQ(decoder.counters().frames, 2u);
}

TEST(VectorNavDecoder, InterleavedBinaryAndAsciiWithGarbageSplitAnywhere) {
  std::vector<std::uint8_t> stream = text("xx$VN");
  for (auto b : hex_bytes("FA 01 09 00 70 05 00 03 0A 00 00 00 48 0E 2C 42 08 4C 37 C1 10 38 8B C2 "
                          "D4 CB")) {
    stream.push_back(b);
  }
  for (auto b : text("$VNYMR,-095.878,+008.933,-009.419,+00.1785,+00.1474,+00.5479,+00.252,"
                     "-03.706,-03.874,-01.012502,-00.234810,+00.247165*66\r\n")) {
    stream.push_back(b);
  }
  for (std::size_t chunk : {std::size_t{1}, std::size_t{3}, std::size_t{17}, stream.size()}) {
    vectornav::Decoder decoder;
    CollectingSink sink;
    testing::feed_in_chunks(decoder, stream, chunk, sink);
    ASSERT_EQ(sink.samples.size(), 2u) << chunk;
    EXPECT_TRUE(sink.samples[1].has_gyro);
  }
}

}  // namespace
}  // namespace imutrack
