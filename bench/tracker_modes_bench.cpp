// ns per sample of the whole Tracker::update in each mode (gyro, 6D, 9D), over BROAD 07's real
// readings (fast rotation, accel and mag every sample, 286 Hz), looped, and with host-clock
// timestamps. Each update depends on the one before, as in a stream.
//   taskset -c 1 build/bench/tracker_modes_bench
// With the reference filters' source present (scripts/fetch-reference-filters), x-io Fusion's and
// VQF's rows (fusion_rows.cpp, vqf_rows.cpp) run in the same process over the same readings.
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <cstdint>
#include <string>
#include <vector>

#include "broad07_readings.hpp"
#include "imutrack/tracker/forward_backward_smoother.hpp"
#include "imutrack/tracker/tracker.hpp"

namespace {

using imutrack::bench::broad07;

// The same readings with host-clock timestamps: each interval off by up to ±30% (a fixed
// pseudo-random sequence), as a daemon that stamps samples on arrival sees them.
const std::vector<imutrack::ImuSample>& broad07_jittered() {
  static const auto samples = [] {
    auto s = broad07();
    std::uint32_t lcg = 12345;
    double t = s.front().t_s;
    for (std::size_t k = 1; k < s.size(); ++k) {
      lcg = lcg * 1664525u + 1013904223u;
      const double jitter = (static_cast<double>(lcg >> 8) / (1u << 24) - 0.5) * 0.6;
      const double dt = broad07()[k].t_s - broad07()[k - 1].t_s;
      t += dt * (1 + jitter);
      s[k].t_s = t;
    }
    return s;
  }();
  return samples;
}

void BM_TrackerUpdate(benchmark::State& state) {
  // A copy whose times move on by the recording's span at each pass, outside the timing (once per
  // 52,518 samples), so that only update() is timed.
  auto samples = state.range(1) ? broad07_jittered() : broad07();
  imutrack::TrackerParams params;
  params.mode = static_cast<imutrack::TrackingMode>(state.range(0));
  imutrack::Tracker tracker(params);
  const double span_s = samples.back().t_s - samples.front().t_s + 0.0035;
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(tracker.update(samples[k]));
    if (++k == samples.size()) {
      state.PauseTiming();
      for (auto& sample : samples) sample.t_s += span_s;
      k = 0;
      state.ResumeTiming();
    }
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_TrackerUpdate)
    ->Name("tracker_update_gyro")
    ->Args({static_cast<int>(imutrack::TrackingMode::gyro), 0});
BENCHMARK(BM_TrackerUpdate)
    ->Name("tracker_update_6d")
    ->Args({static_cast<int>(imutrack::TrackingMode::six_d), 0});
BENCHMARK(BM_TrackerUpdate)
    ->Name("tracker_update_9d")
    ->Args({static_cast<int>(imutrack::TrackingMode::nine_d), 0});
BENCHMARK(BM_TrackerUpdate)
    ->Name("tracker_update_9d_host_clock")
    ->Args({static_cast<int>(imutrack::TrackingMode::nine_d), 1});

// replay --offline's two passes and the averaging, per sample.
void BM_ForwardBackward9d(benchmark::State& state) {
  const auto& samples = broad07();
  imutrack::TrackerParams params;
  params.mode = imutrack::TrackingMode::nine_d;
  for (auto _ : state) {
    benchmark::DoNotOptimize(imutrack::smooth_forward_backward(samples, params));
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(samples.size()));
}
BENCHMARK(BM_ForwardBackward9d)->Name("offline_9d")->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  // Which reference filters this build has rows for (bench/CMakeLists.txt finds their source).
  std::string reference = "none (scripts/fetch-reference-filters, then build again)";
#if defined(IMUTRACK_WITH_FUSION) || defined(IMUTRACK_WITH_VQF)
  reference.clear();
#ifdef IMUTRACK_WITH_FUSION
  reference += "x-io Fusion ";
#endif
#ifdef IMUTRACK_WITH_VQF
  reference += "VQF ";
#endif
  reference += "(built with the project's flags)";
#endif
  benchmark::AddCustomContext("reference filters", reference);
  // Memory freed stays in the process (128 MB before glibc gives it back), whatever ran before:
  // after some rows' frees, glibc's trimming hands offline_9d's memory back at each iteration's
  // end, and faulting it in again took 59 ms of the next one's 12 on this VM.
  mallopt(M_TRIM_THRESHOLD, 128 << 20);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
