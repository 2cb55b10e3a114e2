// SampleClock against a simulated USB-serial adapter with known true times: no sample lost, none
// sharing a time, none after its bytes arrived, and the times close to the true ones.
#include "imutrack/drivers/timing/sample_clock.hpp"
#include "imutrack/drivers/timing/two_sided_times.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "support/serial_delivery.hpp"

namespace imutrack {
namespace {

struct TimingError {
  std::size_t timed = 0;
  double offset_s = 0;            ///< the stream's least transport delay
  double rms_s = 0, worst_s = 0;  ///< of the times less that offset, once scored
  bool increasing = true, causal = true;
};

// The error of each time against the true one plus the stream's least delay: a sample cannot be
// seen before its last byte has crossed the wire and the adapter, and no host-side estimate can
// tell that constant from the sensor's own (it shifts every orientation by the same time).
// With two_sided, the causal times are refined offline as decode and replay do.
TimingError time_stream(const testing::SerialDelivery& d, SampleClock& clock,
                        const std::vector<bool>& lost_bytes = {},
                        TwoSidedTimes* two_sided = nullptr, double scored_after_s = 1.0) {
  std::vector<double> times, out(4096);
  std::vector<double> arrivals;  // per sample: its chunk's arrival
  TimingError e;
  e.offset_s = 1e300;
  std::size_t delivered = 0;
  for (std::size_t i = 0; i < d.chunks.size(); ++i) {
    const auto& c = d.chunks[i];
    delivered += c.samples;
    // The stream's least delay after its first second: the very first chunk, through an empty
    // adapter, comes sooner than any later one can.
    if (d.true_times_s[delivered - 1] >= d.true_times_s.front() + 1.0) {
      e.offset_s = std::min(e.offset_s, c.arrival_s - d.true_times_s[delivered - 1]);
    }
    const bool lost = i < lost_bytes.size() && lost_bytes[i];
    const std::size_t n = clock.time_chunk(c.arrival_s, c.samples, out, lost);
    arrivals.insert(arrivals.end(), c.samples, c.arrival_s);
    if (!two_sided) {
      times.insert(times.end(), out.begin(), out.begin() + static_cast<std::ptrdiff_t>(n));
      continue;
    }
    for (std::size_t j = 0; j < n; ++j) {
      ImuSample s;
      s.t_s = out[j];
      s.time_source = TimeSource::host;
      two_sided->push(s, j + 1 == n ? c.arrival_s : std::nan(""), clock.period_s());
    }
    for (ImuSample s; two_sided->pop(s);) times.push_back(s.t_s);
  }
  if (two_sided) {
    two_sided->finish();
    for (ImuSample s; two_sided->pop(s);) times.push_back(s.t_s);
  }
  e.timed = times.size();
  double sum2 = 0;
  std::size_t counted = 0;
  for (std::size_t k = 0; k < times.size() && k < d.true_times_s.size(); ++k) {
    if (k > 0 && !(times[k] > times[k - 1])) e.increasing = false;
    if (times[k] > arrivals[k]) e.causal = false;
    if (d.true_times_s[k] < d.true_times_s.front() + scored_after_s) continue;
    const double err = times[k] - d.true_times_s[k] - e.offset_s;
    sum2 += err * err, ++counted;
    e.worst_s = std::max(e.worst_s, std::abs(err));
  }
  e.rms_s = std::sqrt(sum2 / static_cast<double>(counted));
  return e;
}

struct Stream {
  const char* name;
  double rate_hz;
  std::size_t bytes_per_sample;
  double baud_bytes_per_s;
};

// WitMotion (three 11-byte packets a sample) and a text line of ~60 bytes (the ascii stream,
// VectorNav ASCII), at the baud rates such streams need, through an FTDI-like adapter.
constexpr Stream kStreams[] = {
    {"WitMotion 100 Hz, 115200 baud", 100.0, 33, 11520.0},
    {"WitMotion 285 Hz, 115200 baud", 285.0, 33, 11520.0},
    {"WitMotion 1 kHz, 921600 baud", 1000.0, 33, 92160.0},
    {"text 100 Hz, 115200 baud", 100.0, 60, 11520.0},
    {"text 1 kHz, 921600 baud", 1000.0, 60, 92160.0},
    {"WitMotion 285 Hz, pty", 285.0, 33, 0.0},
    {"VectorNav $VNIMU 100 Hz, 115200 baud", 100.0, 110, 11520.0},
    {"VectorNav $VNIMU 285 Hz, 921600 baud", 285.0, 110, 92160.0},
};

testing::SerialDelivery two_minutes_of(const Stream& stream) {
  testing::SerialDeliveryModel model;
  model.rate_hz = stream.rate_hz;
  model.seconds = 120.0;
  model.bytes_per_sample = stream.bytes_per_sample;
  model.baud_bytes_per_s = stream.baud_bytes_per_s;
  return testing::simulate_serial_delivery(model);
}

TEST(SampleClock, BurstyDeliveryLosesNothingAndTimesWithinHalfAMillisecond) {
  for (const Stream& stream : kStreams) {
    const auto d = two_minutes_of(stream);
    SampleClock clock;
    const TimingError e = time_stream(d, clock);
    EXPECT_EQ(e.timed, d.true_times_s.size()) << stream.name;
    EXPECT_TRUE(e.increasing) << stream.name;
    EXPECT_TRUE(e.causal) << stream.name;
    EXPECT_LT(e.rms_s, 0.5e-3) << stream.name;
    // The worst is where the adapter's packets beat with the samples and the least delay has not
    // been seen yet: the estimate cannot be earlier than every arrival so far (1.35 ms for text
    // lines at 100 Hz over 10 minutes, 0.34–0.71 ms at 285 Hz and up).
    EXPECT_LT(e.worst_s, 2e-3) << stream.name;
    EXPECT_EQ(clock.counters().missing_periods, 0u) << stream.name;
    EXPECT_NEAR(clock.period_s() * stream.rate_hz, 1.0, 1e-4) << stream.name;  // 80 ppm fast
  }
}

// A busy host: from `from_s` after the stream's start, for `for_s`, the reader is held up
// holds_per_s times a second for up to hold_s, and reads return at most the tty's 4 KB.
struct BusyHost {
  double from_s, for_s, holds_per_s, hold_s;
};

struct BusyRun {
  std::string name;
  TimingError error;  ///< scored from scored_after_s
  SampleClockCounters counters;
};

// The stream timed on that host. Whatever the host does, every sample is timed, in order, and
// none is placed after the bytes that carried it.
BusyRun time_on_busy_host(const Stream& stream, unsigned seed, double seconds, const BusyHost& host,
                          double scored_after_s) {
  testing::SerialDeliveryModel model;
  model.rate_hz = stream.rate_hz;
  model.seconds = seconds;
  model.bytes_per_sample = stream.bytes_per_sample;
  model.baud_bytes_per_s = stream.baud_bytes_per_s;
  model.loaded_from_s = host.from_s;
  model.loaded_for_s = host.for_s;
  model.loaded_holds_per_s = host.holds_per_s;
  model.loaded_hold_s = host.hold_s;
  model.seed = seed;
  const auto d = testing::simulate_serial_delivery(model);
  SampleClock clock;
  BusyRun run{std::string(stream.name) + ", seed " + std::to_string(seed),
              time_stream(d, clock, {}, nullptr, scored_after_s), clock.counters()};
  EXPECT_EQ(run.error.timed, d.true_times_s.size()) << run.name;
  EXPECT_TRUE(run.error.increasing) << run.name;
  EXPECT_TRUE(run.error.causal) << run.name;
  return run;
}

// Busy for the first 3 s (50 holds a second of up to 30 ms: the reader waits three quarters of
// the time), then prompt: the arrivals' mean delay drops for good, which biases a fit over them
// for as long as it remembers. The estimate must be back at the least delay within 10 s of the
// load's end. (Before the least-delayed chunks' own slope was fitted and an early estimate was
// raised after the young phase, WitMotion at 100 Hz was still 12 ms off then.)
TEST(SampleClock, ABusyStartIsForgottenWithinTenSecondsOfItsEnd) {
  for (const Stream& stream : kStreams) {
    for (unsigned seed = 1; seed <= 3; ++seed) {
      const BusyRun run = time_on_busy_host(stream, seed, 60.0, {0.0, 3.0, 50.0, 0.03}, 13.0);
      EXPECT_LT(run.error.rms_s, 0.5e-3) << run.name;
      EXPECT_LT(run.error.worst_s, 1.5e-3) << run.name;
      EXPECT_EQ(run.counters.missing_periods, 0u) << run.name;
    }
  }
}

// Busy for 30 s in the middle (5 holds a second of up to 300 ms): what piled up comes at a
// hold's end in 4 KB reads, the first of which holds only the oldest samples, so it looks like a
// pause. It is not one: no period is missing. (Counted as a pause at once, as before, each such
// read made the index jump, the period fit followed, and the times of every stream but
// WitMotion at 100 Hz ran ~100 ms off for good.)
TEST(SampleClock, ReadsAHostHeldUpAreNotPauses) {
  for (const Stream& stream : kStreams) {
    for (unsigned seed = 1; seed <= 2; ++seed) {
      const BusyRun run = time_on_busy_host(stream, seed, 100.0, {40.0, 30.0, 5.0, 0.3}, 80.0);
      EXPECT_EQ(run.counters.pauses, 0u) << run.name;
      EXPECT_EQ(run.counters.missing_periods, 0u) << run.name;
      // The user can see them where a hold outlasts the 4 KB of a read (at 100 Hz it holds
      // 0.4-1.2 s of samples, and no read looks late).
      if (stream.rate_hz > 200.0) {
        EXPECT_GT(run.counters.late_reads, 0u) << run.name;
      }
      EXPECT_LT(run.error.rms_s, 0.5e-3) << run.name;
      EXPECT_LT(run.error.worst_s, 1e-3) << run.name;
    }
  }
}

// Holds of up to 600 ms twice a second chain into stalls of more than pause_s: those are taken
// for pauses and periods are counted missing that were not (a causal clock cannot tell them from
// a sensor that stopped). What must not happen is the clock running off for good: the period
// moves no faster than a crystal does, so 10 s after the load the times are back within a few
// ms. (Without that limit they stayed 0.2-0.7 s off.)
TEST(SampleClock, AHostStalledForSecondsDoesNotRunTheClockOff) {
  for (const Stream& stream : kStreams) {
    for (unsigned seed = 1; seed <= 2; ++seed) {
      const BusyRun run = time_on_busy_host(stream, seed, 100.0, {40.0, 30.0, 2.0, 0.6}, 80.0);
      EXPECT_LT(run.error.rms_s, 1.5e-3) << run.name;
      EXPECT_LT(run.error.worst_s, 3e-3) << run.name;
    }
  }
}

// Offline, the arrivals after each sample bound it too: the late start of the causal clock at
// 100 Hz goes, and every stream is within 1 ms worst after its first second.
TEST(TwoSidedTimes, OfflineEveryStreamIsWithinAMillisecondWorst) {
  for (const Stream& stream : kStreams) {
    const auto d = two_minutes_of(stream);
    SampleClock causal_clock, clock;
    const TimingError causal = time_stream(d, causal_clock);
    TwoSidedTimes two_sided;
    const TimingError e = time_stream(d, clock, {}, &two_sided);
    EXPECT_EQ(e.timed, d.true_times_s.size()) << stream.name;
    EXPECT_TRUE(e.increasing) << stream.name;
    EXPECT_TRUE(e.causal) << stream.name;  // still never after the bytes that carried it
    EXPECT_LT(e.rms_s, 0.3e-3) << stream.name;
    EXPECT_LT(e.worst_s, 1e-3) << stream.name;
    EXPECT_LE(e.worst_s, causal.worst_s + 1e-6) << stream.name;
  }
}

TEST(TwoSidedTimes, DeviceTimesPassAtOnceAndALostFrameIsNotPulledAPeriodEarly) {
  TwoSidedTimes two_sided(1.0);
  ImuSample device;
  device.t_s = 5.0;
  device.time_source = TimeSource::device;
  two_sided.push(device, std::nan(""), 0.01);
  ImuSample out;
  ASSERT_TRUE(two_sided.pop(out));
  EXPECT_EQ(out.t_s, 5.0);
  // Host-timed samples 10 ms apart, each its own chunk arriving 2 ms after it; one frame lost at
  // k = 50, so from there on the arrivals are a period later than the count says.
  for (int k = 0; k < 400; ++k) {
    ImuSample s;
    s.time_source = TimeSource::host;
    const int taken = k < 50 ? k : k + 1;
    s.t_s = 0.002 + 0.01 * taken;  // the causal clock, which counted the missing period
    two_sided.push(s, 0.002 + 0.01 * taken, 0.01);
  }
  two_sided.finish();
  std::vector<double> times;
  while (two_sided.pop(out)) times.push_back(out.t_s);
  ASSERT_EQ(times.size(), 400u);
  for (int k = 0; k < 400; ++k) {
    const int taken = k < 50 ? k : k + 1;
    EXPECT_NEAR(times[static_cast<std::size_t>(k)], 0.002 + 0.01 * taken, 1e-12) << k;
  }
}

// WitMotion-sized samples at rate_hz and 115200 baud, through the adapter.
testing::SerialDelivery witmotion_delivery(double rate_hz, double seconds) {
  testing::SerialDeliveryModel model;
  model.rate_hz = rate_hz;
  model.seconds = seconds;
  model.baud_bytes_per_s = 11520.0;
  return testing::simulate_serial_delivery(model);
}

// The chunk holding the first sample taken at or after t_s, and that sample's index.
std::pair<std::size_t, std::size_t> chunk_at(const testing::SerialDelivery& d, double t_s) {
  std::size_t chunk = 0, first = 0;
  while (d.true_times_s[first] < t_s) first += d.chunks[chunk++].samples;
  return {chunk, first};
}

TEST(SampleClock, ALostFrameIsAMissingPeriodNotALongInterval) {
  const double rate_hz = 285.0;
  auto d = witmotion_delivery(rate_hz, 20.0);
  // A frame corrupted on the wire at t ≈ 11 s: its sample never arrives, the decoder skips bytes.
  const auto [chunk, sample] = chunk_at(d, 11.0);
  --d.chunks[chunk].samples;
  d.true_times_s.erase(d.true_times_s.begin() + static_cast<std::ptrdiff_t>(sample));
  std::vector<bool> lost(d.chunks.size(), false);
  lost[chunk] = true;
  SampleClock clock;
  const TimingError e = time_stream(d, clock, lost);
  EXPECT_EQ(clock.counters().missing_periods, 1u);
  EXPECT_TRUE(e.increasing);
  EXPECT_TRUE(e.causal);
  // Until the loss is seen (half a second) the samples are a period early; then on time again.
  EXPECT_LT(e.rms_s, 1e-3);
  EXPECT_LT(e.worst_s, 1.0 / rate_hz + 1.5e-3);
}

TEST(SampleClock, APauseIsSkippedAtOnce) {
  auto d = witmotion_delivery(100.0, 30.0);
  // The sensor stops streaming for 2 s at t ≈ 15 s (a reconfiguration), then goes on.
  const auto [chunk, sample] = chunk_at(d, 15.0);
  for (std::size_t j = sample; j < d.true_times_s.size(); ++j) d.true_times_s[j] += 2.0;
  for (std::size_t j = chunk; j < d.chunks.size(); ++j) d.chunks[j].arrival_s += 2.0;
  SampleClock clock;
  const TimingError e = time_stream(d, clock);
  EXPECT_EQ(clock.counters().pauses, 1u);
  EXPECT_EQ(clock.counters().missing_periods, 200u);  // 2 s at 100 Hz
  EXPECT_TRUE(e.increasing);
  EXPECT_TRUE(e.causal);
  // The first chunk after the pause is placed at its latest (its delay is not known yet); each
  // less delayed one after it brings the estimate back towards the true times.
  EXPECT_LT(e.rms_s, 1e-3);
}

TEST(SampleClock, TheFirstChunkOfSeveralSamplesWaitsForTheSecond) {
  SampleClock clock;
  std::vector<double> out(8);
  EXPECT_EQ(clock.time_chunk(10.0, 3, out), 0u);
  EXPECT_EQ(clock.pending(), 3u);
  ASSERT_EQ(clock.time_chunk(10.02, 2, out), 5u);
  // 2 samples in 20 ms: a period of 10 ms, the first chunk's samples 10 ms apart up to 10.0 s.
  EXPECT_NEAR(out[0], 9.98, 1e-12);
  EXPECT_NEAR(out[1], 9.99, 1e-12);
  EXPECT_NEAR(out[2], 10.0, 1e-12);
  EXPECT_NEAR(out[3], 10.01, 1e-6);
  EXPECT_NEAR(out[4], 10.02, 1e-6);
  EXPECT_EQ(clock.pending(), 0u);
}

}  // namespace
}  // namespace imutrack
