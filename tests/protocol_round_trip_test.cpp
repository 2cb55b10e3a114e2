// Encode → decode reproduces samples, within each format's resolution, for every protocol.
#include <gtest/gtest.h>

#include <ostream>
#include <random>

#include "imutrack/drivers/protocols/encoder.hpp"
#include "support/decoder_harness.hpp"

namespace imutrack {
namespace {

struct RoundTripCase {
  const char* name;
  const char* protocol;
  const char* ascii_columns;
  double gyro_tol_rad_s, accel_tol_m_s2, mag_tol_uT;  // half the format's resolution, or float32's
  double time_tol_s;
  bool device_time, carries_accel, carries_mag;
};

void PrintTo(const RoundTripCase& c, std::ostream* os) {
  *os << c.name;
}

class RoundTrip : public ::testing::TestWithParam<RoundTripCase> {};

TEST_P(RoundTrip, EncodeThenDecodeReproducesTheSamples) {
  const RoundTripCase& c = GetParam();
  DecoderOptions options;
  options.ascii_columns = c.ascii_columns;
  auto encoder = make_encoder(c.protocol, options);
  auto decoder = make_decoder(c.protocol, options);
  ASSERT_TRUE(encoder && decoder);

  std::mt19937 rng(17);
  std::uniform_real_distribution<double> rate(-20.0, 20.0), accel(-50.0, 50.0), mag(-60.0, 60.0);
  std::vector<ImuSample> sent(500);
  testing::CollectingSink sink;
  for (std::size_t k = 0; k < sent.size(); ++k) {
    ImuSample& s = sent[k];
    s.t_s = 1.0 + 0.01 * static_cast<double>(k);
    s.gyro_rad_s = {rate(rng), rate(rng), rate(rng)};
    s.accel_m_s2 = Eigen::Vector3d(accel(rng), accel(rng), accel(rng));
    s.mag_uT = Eigen::Vector3d(mag(rng), mag(rng), mag(rng));
    std::vector<std::uint8_t> bytes;
    encoder->encode(s, bytes);
    decoder->feed(bytes, s.t_s, sink);  // host time = sample time, for the host-timed formats
  }
  EXPECT_EQ(decoder->counters().checksum_errors, 0u);
  EXPECT_EQ(decoder->counters().bytes_skipped, 0u);
  // Decoders that assemble cycles (WitMotion) hold the last one until the next cycle starts.
  ASSERT_GE(sink.samples.size(), sent.size() - 1);
  for (std::size_t k = 0; k < sink.samples.size(); ++k) {
    const ImuSample& got = sink.samples[k].imu;
    const ImuSample& want = sent[k];
    SCOPED_TRACE("sample " + std::to_string(k));
    ASSERT_TRUE(sink.samples[k].has_gyro);
    EXPECT_EQ(got.time_source, c.device_time ? TimeSource::device : TimeSource::host);
    EXPECT_NEAR(got.t_s, want.t_s, c.time_tol_s);
    EXPECT_LE((got.gyro_rad_s - want.gyro_rad_s).cwiseAbs().maxCoeff(), c.gyro_tol_rad_s);
    ASSERT_EQ(got.accel_m_s2.has_value(), c.carries_accel);
    if (c.carries_accel) {
      EXPECT_LE((*got.accel_m_s2 - *want.accel_m_s2).cwiseAbs().maxCoeff(), c.accel_tol_m_s2);
    }
    ASSERT_EQ(got.mag_uT.has_value(), c.carries_mag);
    if (c.carries_mag) {
      EXPECT_LE((*got.mag_uT - *want.mag_uT).cwiseAbs().maxCoeff(), c.mag_tol_uT);
    }
  }
}

constexpr double kF32 = 4e-6;  // float32 at |x| ≤ 60: 60 · 2⁻²⁴
INSTANTIATE_TEST_SUITE_P(
    EveryProtocol, RoundTrip,
    ::testing::Values(
        RoundTripCase{"xsens", "xsens", "", kF32, kF32, 0, 5e-5, true, true, false},
        RoundTripCase{"mip", "mip", "", kF32, kF32, kF32, 1e-9, true, true, true},
        RoundTripCase{"vectornav", "vectornav", "", kF32, kF32, kF32, 1e-9, true, true, true},
        // int16 at 2000 °/s and 16 g full scale: 1.07e-3 rad/s and 4.8e-3 m/s² per count.
        RoundTripCase{"witmotion", "witmotion", "", 0.54e-3, 2.4e-3, 0, 0, false, true, false},
        // MotionCal counts: 1/16 °/s, 1/8192 g, 0.1 µT.
        RoundTripCase{"ascii_motioncal", "ascii", "motioncal", 0.55e-3, 0.6e-3, 0.05, 0, false,
                      true, true},
        RoundTripCase{"ascii_columns", "ascii", "t:ms,gx:dps,gy:dps,gz:dps,ax:g,ay:g,az:g", 1e-7,
                      1e-7, 0, 1e-9, true, true, false}),
    [](const auto& test_case) { return std::string(test_case.param.name); });

}  // namespace
}  // namespace imutrack
