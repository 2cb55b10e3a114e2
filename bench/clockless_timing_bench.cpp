// SampleClock over 10 minutes of a clockless sensor behind a simulated FTDI adapter (62-byte
// packets, 16 ms latency timer, host jitter, a crystal 80 ± 20 ppm fast): the time it takes per
// chunk, and the figures it reaches: samples lost, RMS and worst time error after the first
// second (less the stream's least transport delay there, which no receiver can see), that
// delay, and the worst lateness any causal estimate must have (bound_ms: the least delay seen so
// far above the stream's, before the stream has shown its least); the worst error of the
// offline two-sided times (offline_worst_ms); and the RMS orientation error of a coning gyro
// integrated at the causal and offline times against the true ones (orient_deg,
// offline_orient_deg). The second argument is the host: 0 quiet; 1 busy for the first 3 s (50
// holds a second of up to 30 ms), scored from 10 s after; 2 busy from 40 s to 70 s (5 holds a
// second of up to 300 ms, what piled up read in 4 KB pieces), scored from 80 s.
//
// BM_ClocklessTiming: the protocols' real bytes (their encoders' frames, whose text lines vary
// in length) through the same adapter on a quiet host, decoded and timed by ClocklessTiming as
// the daemon times them: second argument 0 by the arrivals alone, 1 with the line's rate (the
// bytes around each sample bound its time). late_ms is the median of the times' error, how late
// they are of when the samples were taken; rms_ms and worst_ms are of the error less it, after
// the first second; orient_deg as above.
//   build/bench/clockless_timing_bench
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "imutrack/drivers/protocols/decoder.hpp"
#include "imutrack/drivers/timing/clockless_timing.hpp"
#include "imutrack/drivers/timing/sample_clock.hpp"
#include "imutrack/drivers/timing/two_sided_times.hpp"
#include "imutrack/tracker/s3.hpp"
#include "imutrack/tracker/tracker.hpp"
#include "support/clockless_stream.hpp"
#include "support/serial_delivery.hpp"
#include "support/synthetic_motion.hpp"

namespace {

using imutrack::testing::SerialDeliveryModel;

struct Stream {
  double rate_hz;
  std::size_t bytes_per_sample;
  double baud_bytes_per_s;
};

// WitMotion (33 bytes a sample), a text line of the ascii stream (60) and VectorNav's ASCII
// $VNIMU record (110: 921600 baud carries it at up to 800 Hz, not 1 kHz).
constexpr Stream kStreams[] = {
    {100, 33, 11520},  {285, 33, 11520},  {1000, 33, 92160}, {100, 60, 11520},  {285, 60, 92160},
    {1000, 60, 92160}, {100, 110, 11520}, {285, 110, 92160}, {800, 110, 92160},
};

void BM_SampleClock(benchmark::State& state) {
  const Stream& s = kStreams[state.range(0)];
  SerialDeliveryModel model;
  model.rate_hz = s.rate_hz;
  model.seconds = 600.0;
  model.bytes_per_sample = s.bytes_per_sample;
  model.baud_bytes_per_s = s.baud_bytes_per_s;
  double scored_after_s = 1.0;
  if (state.range(1) == 1) {
    model.loaded_for_s = 3.0;
    model.loaded_holds_per_s = 50.0;
    model.loaded_hold_s = 0.03;
    scored_after_s = 13.0;
  } else if (state.range(1) == 2) {
    model.loaded_from_s = 40.0;
    model.loaded_for_s = 30.0;
    model.loaded_holds_per_s = 5.0;
    model.loaded_hold_s = 0.3;
    scored_after_s = 80.0;
  }
  const auto d = imutrack::testing::simulate_serial_delivery(model);
  std::vector<double> times(d.true_times_s.size()), out(4096);
  for (auto _ : state) {
    imutrack::SampleClock clock;
    std::size_t next = 0;
    for (const auto& c : d.chunks) {
      const std::size_t n = clock.time_chunk(c.arrival_s, c.samples, out);
      std::copy_n(out.begin(), n, times.begin() + static_cast<std::ptrdiff_t>(next));
      next += n;
    }
    benchmark::DoNotOptimize(times.data());
    state.counters["lost"] = static_cast<double>(d.true_times_s.size() - next);
    state.counters["missing"] = static_cast<double>(clock.counters().missing_periods);
  }
  // The least transport delay of the scored stream (once scored): the constant no
  // receiver can see. The very first chunk, sent through an empty adapter, comes sooner than any
  // later one can, so it is not the stream's.
  const auto scored = [&](std::size_t k) {
    return d.true_times_s[k] - d.true_times_s.front() >= scored_after_s;
  };
  double least_delay = 1e300;
  for (std::size_t i = 0, k = 0; i < d.chunks.size(); ++i) {
    k += d.chunks[i].samples;
    if (scored(k - 1))
      least_delay = std::min(least_delay, d.chunks[i].arrival_s - d.true_times_s[k - 1]);
  }
  // How late a causal estimate must be at worst: until the least delay has been seen, the least
  // delay seen so far (the first chunk's aside) is above it, and nothing in the arrivals says
  // by how much.
  double causal_bound = 0.0, seen = 1e300;
  for (std::size_t i = 0, k = 0; i < d.chunks.size(); ++i) {
    k += d.chunks[i].samples;
    if (i > 0) seen = std::min(seen, d.chunks[i].arrival_s - d.true_times_s[k - 1]);
    if (scored(k - 1)) causal_bound = std::max(causal_bound, seen - least_delay);
  }
  double sum2 = 0, worst = 0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < times.size(); ++k) {
    if (!scored(k)) continue;
    const double e = times[k] - d.true_times_s[k] - least_delay;
    sum2 += e * e, worst = std::max(worst, std::abs(e)), ++n;
  }
  state.counters["bound_ms"] = causal_bound * 1e3;

  // Offline: the same times refined with the arrivals after each sample (decode, replay).
  std::vector<double> refined;
  {
    imutrack::SampleClock clock;
    imutrack::TwoSidedTimes two_sided;
    for (const auto& c : d.chunks) {
      const std::size_t timed = clock.time_chunk(c.arrival_s, c.samples, out);
      for (std::size_t j = 0; j < timed; ++j) {
        imutrack::ImuSample sample;
        sample.t_s = out[j];
        sample.time_source = imutrack::TimeSource::host;
        two_sided.push(sample, j + 1 == timed ? c.arrival_s : std::nan(""), clock.period_s());
      }
      for (imutrack::ImuSample sample; two_sided.pop(sample);) refined.push_back(sample.t_s);
    }
    two_sided.finish();
    for (imutrack::ImuSample sample; two_sided.pop(sample);) refined.push_back(sample.t_s);
  }
  double refined_worst = 0.0;
  for (std::size_t k = 0; k < refined.size(); ++k) {
    if (scored(k)) {
      refined_worst =
          std::max(refined_worst, std::abs(refined[k] - d.true_times_s[k] - least_delay));
    }
  }
  state.counters["offline_worst_ms"] = refined_worst * 1e3;

  // What the times do to an orientation: a coning motion's gyro (0.6 rad/s) integrated at the
  // estimated times against the same samples at the true ones, once scored, RMS.
  const auto orientation_rms_deg = [&](const std::vector<double>& t) {
    const imutrack::testing::ConingMotion motion{.half_cone_rad = 0.3, .cone_rate_rad_s = 2.0};
    const auto samples = imutrack::testing::coning_samples(motion, s.rate_hz, model.seconds);
    imutrack::TrackerParams gyro_only;
    gyro_only.mode = imutrack::TrackingMode::gyro;
    imutrack::Tracker estimated(gyro_only), ideal(gyro_only);
    double angle2 = 0.0;
    std::size_t counted = 0;
    for (std::size_t k = 0; k < t.size() && k < samples.size(); ++k) {
      if (!scored(k)) continue;
      imutrack::ImuSample at_estimate = samples[k], at_true = samples[k];
      at_estimate.t_s = t[k];
      at_true.t_s = d.true_times_s[k];
      const double a =
          imutrack::s3::rotation_angle(estimated.update(at_estimate).q, ideal.update(at_true).q);
      angle2 += a * a, ++counted;
    }
    return std::sqrt(angle2 / static_cast<double>(counted)) * 180.0 / std::numbers::pi;
  };
  state.counters["orient_deg"] = orientation_rms_deg(times);
  state.counters["offline_orient_deg"] = orientation_rms_deg(refined);
  state.counters["Hz"] = s.rate_hz;
  state.counters["bytes"] = static_cast<double>(s.bytes_per_sample);
  state.counters["rms_ms"] = std::sqrt(sum2 / static_cast<double>(n)) * 1e3;
  state.counters["worst_ms"] = worst * 1e3;
  state.counters["delay_ms"] = least_delay * 1e3;
  // items_per_second: chunks timed a second
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * d.chunks.size()));
}
BENCHMARK(BM_SampleClock)
    ->ArgsProduct({benchmark::CreateDenseRange(0, 8, 1), {0, 1, 2}})
    ->Unit(benchmark::kMillisecond);

struct ProtocolStream {
  const char* protocol;
  bool vectornav_ascii;
  double rate_hz;
  double baud;  ///< the lowest standard rate the frames fill at most 80% of
};

constexpr ProtocolStream kProtocolStreams[] = {
    {"witmotion", false, 100, 115200},  {"witmotion", false, 285, 115200},
    {"witmotion", false, 1000, 460800}, {"ascii", false, 100, 115200},
    {"ascii", false, 285, 230400},      {"ascii", false, 1000, 921600},
    {"vectornav", true, 100, 230400},   {"vectornav", true, 285, 460800},
};

void BM_ClocklessTiming(benchmark::State& state) {
  const ProtocolStream& p = kProtocolStreams[state.range(0)];
  const bool by_bytes = state.range(1) == 1;
  const imutrack::testing::ClocklessStream stream{p.protocol, p.vectornav_ascii, p.rate_hz, p.baud};
  const auto sent = imutrack::testing::clockless_stream_bytes(stream, 600.0);
  std::vector<double> times;
  for (auto _ : state) {
    times = imutrack::testing::time_clockless_bytes(stream, sent, by_bytes ? p.baud : 0.0).times_s;
    benchmark::DoNotOptimize(times.data());
  }
  const auto scored = [&](std::size_t k) {
    return sent.true_times_s[k] - sent.true_times_s.front() >= 1.0;
  };
  const auto error = imutrack::testing::time_error_figures(times, sent.true_times_s, 1.0);
  imutrack::TrackerParams gyro_only;
  gyro_only.mode = imutrack::TrackingMode::gyro;
  imutrack::Tracker estimated(gyro_only), ideal(gyro_only);
  double angle2 = 0.0;
  std::size_t counted = 0;
  for (std::size_t k = 0; k < times.size(); ++k) {
    if (!scored(k)) continue;
    imutrack::ImuSample at_estimate = sent.samples[k], at_true = sent.samples[k];
    at_estimate.t_s = times[k];
    at_true.t_s = sent.true_times_s[k];
    const double a =
        imutrack::s3::rotation_angle(estimated.update(at_estimate).q, ideal.update(at_true).q);
    angle2 += a * a, ++counted;
  }
  state.counters["Hz"] = p.rate_hz;
  state.counters["lost"] = static_cast<double>(sent.true_times_s.size() - times.size());
  state.counters["late_ms"] = error.median_s * 1e3;
  state.counters["rms_ms"] = error.rms_s * 1e3;
  state.counters["worst_ms"] = error.worst_s * 1e3;
  state.counters["orient_deg"] =
      std::sqrt(angle2 / static_cast<double>(counted)) * 180.0 / std::numbers::pi;
  // items_per_second: reads decoded and timed a second
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * sent.packets.size()));
}
BENCHMARK(BM_ClocklessTiming)
    ->ArgsProduct({benchmark::CreateDenseRange(0, 7, 1), {0, 1}})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
