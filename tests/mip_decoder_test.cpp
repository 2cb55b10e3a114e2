// The MicroStrain MIP decoder against a real 8,384-packet capture and the SDK's vectors.
#include <gtest/gtest.h>

#include "imutrack/drivers/protocols/mip.hpp"
#include "support/decoder_harness.hpp"

namespace imutrack {
namespace {

using testing::CollectingSink;
using testing::hex_bytes;

TEST(MipDecoder, FletcherChecksumMatchesTheSdksWorkedExamples) {
  EXPECT_EQ(mip::fletcher16(hex_bytes("75 65 01 04 04 F1 06 00").data(), 8), 0xDA74);  // M1
  EXPECT_EQ(mip::fletcher16(hex_bytes("75 65 01 00").data(), 4), 0xDB05);              // M7
  EXPECT_EQ(mip::fletcher16(hex_bytes("75 65 01 02 02 01").data(), 6), 0xE0C6);        // M9
}

TEST(MipDecoder, RealCaptureDecodesToExactly8384ValidPackets) {
  // mip_sdk test/data/mip_data.bin: ACKs, 0x80 IMU, 0x82 filter and GNSS packets, no junk.
  const auto bytes = testing::read_binary(testing::test_data("protocols/mip_data.bin"));
  ASSERT_EQ(bytes.size(), 368940u);
  mip::Decoder decoder;
  CollectingSink sink;
  testing::feed_in_chunks(decoder, bytes, 4096, sink);
  const DecoderCounters& c = decoder.counters();
  EXPECT_EQ(c.frames, 8384u);
  EXPECT_EQ(c.checksum_errors, 0u);
  EXPECT_EQ(c.bytes_skipped, 0u);
  EXPECT_EQ(c.truncated_frames, 0u);
  EXPECT_EQ(c.frames, c.samples + c.unknown_messages);

  // M2, the first IMU packet (packet 1): reference time, scaled accel and gyro.
  ASSERT_FALSE(sink.samples.empty());
  const DeviceSample& m2 = sink.samples[0];
  EXPECT_EQ(*m2.device_ticks, 282809000000u);
  EXPECT_EQ(m2.imu.time_source, TimeSource::device);
  EXPECT_DOUBLE_EQ(m2.imu.t_s, 282.809);
  ASSERT_TRUE(m2.has_gyro);
  EXPECT_NEAR(m2.imu.gyro_rad_s.x(), -0.00303058675, 1e-11);
  EXPECT_NEAR(m2.imu.gyro_rad_s.y(), 0.000311468117, 1e-12);
  EXPECT_NEAR(m2.imu.gyro_rad_s.z(), -0.00426878734, 1e-11);
  EXPECT_NEAR(m2.imu.accel_m_s2->z(), -0.985640049 * mip::kStandardGravity, 1e-8);
  // M3, packet 2: mag only, no rate, no time: a sample without gyro.
  EXPECT_FALSE(sink.samples[1].has_gyro);
  EXPECT_NEAR(sink.samples[1].imu.mag_uT->y(), 28.4423113, 1e-6);

  // The IMU stream is 125 Hz on the device clock: consecutive gyro samples 8 ms apart.
  std::vector<double> times;
  for (const auto& s : sink.samples) {
    if (s.has_gyro && s.imu.time_source == TimeSource::device) times.push_back(s.imu.t_s);
  }
  ASSERT_GT(times.size(), 1000u);
  int eight_ms = 0;
  for (std::size_t i = 1; i < times.size(); ++i)
    eight_ms += std::abs(times[i] - times[i - 1] - 0.008) < 1e-9;
  EXPECT_GT(eight_ms, static_cast<int>(times.size()) * 9 / 10);
}

TEST(MipDecoder, EveryDocumentedPacketPassesItsChecksum) {
  // M4 (IMU with Euler), M5 (filter set), M6 (SDK example), M8 (3DM message format), M9 (ping),
  // M10 (ping ACK), M11 (osgar 3DM command), M13 (GNSS set).
  const char* packets[] = {
      "75 65 80 4C 0A D5 00 00 00 41 DA 29 16 40 0A D6 00 00 00 00 00 7A 12 00 0E 04 3C 89 68 97 "
      "BB D2 85 44 BF 7C 30 F9 0E 05 BB 4A A2 1F 3A 86 A4 3A BB 8F 03 13 0E 06 3D 7A FF D6 3E 91 "
      "9F E8 3E 79 FF D6 0E 0C BC CC 20 78 3C B6 C5 13 BF 95 11 9D 7A C2",
      "75 65 82 1A 0A D5 00 00 00 41 DD BC 9D 40 10 05 3B DE B6 FF 3C 8E DC 20 BF 93 B5 92 00 01 "
      "4F 07",
      "75 65 80 4C 0A D5 00 00 00 05 5E E6 7C C0 0A D6 00 00 00 01 4E 43 4A 00 0E 04 3D 9E E8 8D "
      "38 7F DB 00 BF 7A AF 03 0E 05 BB 0C 1E 30 BB 57 2E 68 BB AA 24 AE 0E 07 BC 8A AC 80 BC 72 "
      "C5 0E BC C4 E2 C1 0E 08 3E EE 3D 9F BD 66 DA DD C0 AF DE F5 91 96",
      "75 65 0C 0E 0E 0F 01 80 03 D5 00 0A 04 00 0A 05 00 0A 91 CE",
      "75 65 01 02 02 01 E0 C6",
      "75 65 01 04 04 F1 01 00 D5 6A",
      "75 65 0C 20 0D 08 01 03 12 00 0A 04 00 0A 05 00 0A 13 0A 01 05 11 00 0A 10 00 0A 01 00 0A "
      "02 00 0A 03 00 0A D4 3D",
      "75 65 81 43 2C 03 40 48 F4 AC 14 C6 60 A2 40 2C 66 41 0E BE 08 E4 40 71 A3 68 72 B0 20 C5 "
      "40 6D B3 5C 28 F5 C2 90 40 08 E5 60 40 62 F1 AA 00 1F 0F 08 07 E3 06 10 09 0D 11 00 00 00 "
      "00 00 03 08 0B 00 09 00 00 00 07 D7 16"};
  mip::Decoder decoder;
  CollectingSink sink;
  for (const char* hex : packets) decoder.feed(hex_bytes(hex), 0.0, sink);
  EXPECT_EQ(decoder.counters().frames, 8u);
  EXPECT_EQ(decoder.counters().checksum_errors, 0u);
  EXPECT_EQ(decoder.counters().unknown_messages, 6u);  // filter, commands, replies, GNSS
  ASSERT_EQ(sink.samples.size(), 2u);                  // M4 and M6, the IMU sets
  EXPECT_NEAR(sink.samples[0].imu.gyro_rad_s.x(), -0.00309193856, 1e-11);  // M4
  EXPECT_EQ(*sink.samples[1].device_ticks, 23067000000u);                  // M6: 23.067 s
  EXPECT_NEAR(sink.samples[1].imu.accel_m_s2->x(), 0.077592 * mip::kStandardGravity, 1e-6);
}

TEST(MipDecoder, DeltaThetaGivesTheRateWhenScaledGyroIsAbsent) {
  // M6 (SDK example) with the scaled gyro field removed: Δθ / Δt from 0x07 and 0xD6.
  std::vector<std::uint8_t> f = hex_bytes(
      "75 65 80 3E 0A D5 00 00 00 05 5E E6 7C C0 0A D6 00 00 00 01 4E 43 4A 00 0E 04 3D 9E E8 8D "
      "38 7F DB 00 BF 7A AF 03 0E 07 BC 8A AC 80 BC 72 C5 0E BC C4 E2 C1 0E 08 3E EE 3D 9F BD 66 "
      "DA DD C0 AF DE F5");
  const std::uint16_t ck = mip::fletcher16(f.data(), f.size());
  f.push_back(static_cast<std::uint8_t>(ck >> 8));
  f.push_back(static_cast<std::uint8_t>(ck));
  mip::Decoder decoder;
  CollectingSink sink;
  decoder.feed(f, 0.0, sink);
  ASSERT_EQ(sink.samples.size(), 1u);
  ASSERT_TRUE(sink.samples[0].has_gyro);
  EXPECT_NEAR(sink.samples[0].imu.gyro_rad_s.x(), -0.0169279575 / 5.608, 1e-9);
  EXPECT_TRUE(sink.samples[0].delta_q.has_value());
}

TEST(MipDecoder, RealFragmentStreamYieldsOnePacketAndHoldsTheTruncatedOne) {
  // M12, robotika/osgar test_lord_imu.py SAMPLE_DATA: 16 bytes of a previous packet's tail, one
  // good packet, then the start of a packet whose body has not arrived.
  const auto bytes = hex_bytes(
      "0E 06 3D EA 01 19 3E C3 52 D2 3E DB 3F 56 1E 93 75 65 80 2A 0E 04 3C 87 43 97 BD 46 25 D4 "
      "BF 7F B4 14 0E 05 BA 2E D6 53 BA 29 62 EB B9 F6 F7 80 0E 06 3D EA 44 10 3E C3 5C D5 3E DB "
      "34 1D DA 04 75 65 80 2A 0E 04 3C 9D 1C A3 BD 53 19 D9 BF 7F BC 5E 0E 05 BA 73 D7 57 B9 15 "
      "03 A0 BA 44 FF 63 0E 06 3D EA");
  ASSERT_EQ(bytes.size(), 100u);
  for (std::size_t chunk : {std::size_t{1}, std::size_t{5}, std::size_t{100}}) {
    mip::Decoder decoder;
    CollectingSink sink;
    testing::feed_in_chunks(decoder, bytes, chunk, sink);
    ASSERT_EQ(sink.samples.size(), 1u) << chunk;
    EXPECT_EQ(decoder.counters().bytes_skipped, 16u);
    EXPECT_NEAR(sink.samples[0].imu.gyro_rad_s.x(), -0.000666951004, 1e-12);
    EXPECT_NEAR(sink.samples[0].imu.mag_uT->z(), 42.8131968, 1e-6);
    EXPECT_EQ(sink.samples[0].imu.time_source, TimeSource::host);
  }
}

TEST(MipDecoder, AFalseHeaderInsideCorruptionDoesNotLoseTheNextPacket) {
  const auto good = hex_bytes(
      "75 65 80 30 0A D5 00 00 00 41 D8 BA E0 40 0A D6 00 00 00 00 00 7A 12 00 0E 04 3C 8E AF 72 "
      "BB DA 68 18 BF 7C 52 E8 0E 05 BB 46 9C CF 39 A3 4C 8B BB 8B E1 2F D7 71");
  // A false header announcing 0x20 bytes, cut short by the real packet.
  std::vector<std::uint8_t> stream = hex_bytes("75 65 80 20 01 02 03");
  stream.insert(stream.end(), good.begin(), good.end());
  stream.insert(stream.end(), good.begin(), good.end());
  mip::Decoder decoder;
  CollectingSink sink;
  testing::feed_in_chunks(decoder, stream, 3, sink);
  EXPECT_EQ(sink.samples.size(), 2u);
  EXPECT_EQ(decoder.counters().checksum_errors, 1u);
}

}  // namespace
}  // namespace imutrack
