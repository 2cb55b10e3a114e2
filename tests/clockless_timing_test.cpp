// ClocklessTiming over the real bytes of each clockless protocol behind a simulated USB-serial
// adapter (support/clockless_stream.hpp), and the byte offsets it times by: with the line's rate
// set, the bytes around each sample bound its time as closely as a chunk that ends with it
// would, so the least delay is known from the first second on.
#include "imutrack/drivers/timing/clockless_timing.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "imutrack/drivers/protocols/encoder.hpp"
#include "support/clockless_stream.hpp"

namespace imutrack {
namespace {

using testing::ClocklessStream;

struct Figures : testing::TimeErrorFigures {
  std::size_t timed = 0;
  bool increasing = true;
};

// The times' error against the true ones less its median (the delay from a sample to its first
// byte, which no receiver can see, is a constant of the sensor), and whether they increase.
Figures figures(const testing::TimedClocklessStream& s, double from_s) {
  Figures f;
  static_cast<testing::TimeErrorFigures&>(f) =
      testing::time_error_figures(s.times_s, s.true_times_s, from_s);
  f.timed = s.times_s.size();
  for (std::size_t k = 1; k < s.times_s.size(); ++k) {
    if (!(s.times_s[k] > s.times_s[k - 1])) f.increasing = false;
  }
  return f;
}

// Each protocol without a clock at 100, 285 and 1,000 Hz (VectorNav's ASCII at 100 and 285:
// 1 kHz needs more than 921600 baud), at the lowest standard baud rate that carries it.
std::vector<ClocklessStream> streams() {
  std::vector<ClocklessStream> out;
  const auto add = [&](const char* protocol, bool vectornav_ascii, double rate_hz) {
    const auto samples = testing::clockless_stream_samples(rate_hz, 10.0);
    out.push_back({protocol, vectornav_ascii, rate_hz,
                   testing::lowest_standard_baud(protocol, vectornav_ascii, rate_hz, samples)});
  };
  for (const double rate : {100.0, 285.0, 1000.0}) add("witmotion", false, rate);
  for (const double rate : {100.0, 285.0, 1000.0}) add("ascii", false, rate);
  for (const double rate : {100.0, 285.0}) add("vectornav", true, rate);
  return out;
}

std::string name(const ClocklessStream& s) {
  return s.protocol + (s.vectornav_ascii ? " ascii" : "") + " at " +
         std::to_string(static_cast<int>(s.rate_hz)) + " Hz";
}

TEST(FrameOffsets, PointIntoTheFirstFrameOfEachSample) {
  const auto samples = testing::clockless_stream_samples(100.0, 0.5);
  for (const char* protocol : {"witmotion", "ascii", "vectornav", "mip", "xsens"}) {
    for (const bool vectornav_ascii : {false, true}) {
      if (vectornav_ascii && std::string(protocol) != "vectornav") continue;
      DecoderOptions options;
      options.vectornav_ascii = vectornav_ascii;
      std::vector<std::uint8_t> bytes;
      std::vector<std::size_t> starts;  // sample k's bytes are [starts[k], starts[k + 1])
      const auto encoder = make_encoder(protocol, options);
      for (const ImuSample& s : samples) {
        starts.push_back(bytes.size());
        encoder->encode(s, bytes);
      }
      starts.push_back(bytes.size());
      struct Offsets final : SampleSink {
        std::vector<std::uint64_t> values;
        void on_sample(const DeviceSample& s) override {
          if (s.has_gyro) values.push_back(s.frame_offset);
        }
      } offsets;
      const auto decoder = make_decoder(protocol, options);
      for (std::size_t begin = 0; begin < bytes.size(); begin += 7) {  // frames split anywhere
        decoder->feed(
            std::span(bytes).subspan(begin, std::min<std::size_t>(7, bytes.size() - begin)), 0.0,
            offsets);
      }
      const std::string what = std::string(protocol) + (vectornav_ascii ? " ascii" : "");
      EXPECT_EQ(decoder->bytes_fed(), bytes.size()) << what;
      ASSERT_EQ(offsets.values.size(), samples.size()) << what;
      for (std::size_t k = 0; k < samples.size(); ++k) {
        EXPECT_EQ(offsets.values[k], starts[k]) << what << ", sample " << k;
      }
    }
  }
}

TEST(ClocklessTiming, TheBytesAroundEachSampleTimeItWithinAMillisecondAfterTheFirstSecond) {
  for (const ClocklessStream& s : streams()) {
    ASSERT_GT(s.baud, 0) << name(s);
    const auto timed = testing::time_clockless_stream(s, 60.0, s.baud);
    const Figures f = figures(timed, 1.0);
    EXPECT_EQ(f.timed, timed.true_times_s.size()) << name(s);
    EXPECT_TRUE(f.increasing) << name(s);
    EXPECT_TRUE(timed.times_by_bytes) << name(s);
    EXPECT_EQ(timed.missing_periods, 0u) << name(s);
    EXPECT_LT(f.rms_s, 0.5e-3) << name(s);
    EXPECT_LT(f.worst_s, 1e-3) << name(s);
    // And close to when each sample was taken, not to when its packet left: by the arrivals
    // alone the 100 Hz streams run 2.6-5 ms late, most of a packet's wait.
    EXPECT_LT(f.median_s, 0.5e-3) << name(s);
    EXPECT_GE(f.median_s, 0.0) << name(s);
  }
}

TEST(ClocklessTiming, BytesFasterThanTheLineSwitchTheBoundsOff) {
  // Told an eighth of the line's rate (a pseudo-terminal written faster than the rate set), the
  // bounds would be eight times too early: within a second the bytes outrun the rate told, the
  // bounds are dropped, and the clock starts over from the arrivals.
  ClocklessStream s{"witmotion", false, 1000.0, 460800.0};
  const auto timed = testing::time_clockless_stream(s, 20.0, s.baud / 8);
  EXPECT_FALSE(timed.times_by_bytes);
  const Figures f = figures(timed, 5.0);
  EXPECT_EQ(f.timed, timed.true_times_s.size());
  EXPECT_TRUE(f.increasing);
  EXPECT_LT(f.worst_s, 1e-3);
  // Told nothing, the same stream is timed by its arrivals.
  const auto unset = testing::time_clockless_stream(s, 20.0, 0.0);
  EXPECT_FALSE(unset.times_by_bytes);
  EXPECT_LT(figures(unset, 5.0).worst_s, 1e-3);
}

}  // namespace
}  // namespace imutrack
