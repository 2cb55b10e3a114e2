// `calibrate bias` on one hour at 1 kHz (3.6 M synthetic samples at rest): static detection and
// the robust Ceres fit, each timed.
//   build/bench/calibration_bench
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "imutrack/calibration/gyro_bias_fit.hpp"
#include "imutrack/calibration/static_intervals.hpp"

namespace {

const std::vector<imutrack::ImuSample>& one_hour_at_1khz() {
  static const std::vector<imutrack::ImuSample> samples = [] {
    std::vector<imutrack::ImuSample> s(3'600'000);
    std::mt19937 rng(1);
    std::normal_distribution<double> n(0.0, 1.7e-3);
    for (std::size_t k = 0; k < s.size(); ++k) {
      s[k].t_s = static_cast<double>(k) * 1e-3;
      s[k].gyro_rad_s = {3.5e-3 + n(rng), 2.1e-3 + n(rng), -4.0e-3 + n(rng)};
      s[k].accel_m_s2 = Eigen::Vector3d(n(rng), n(rng), 9.81 + n(rng));
    }
    return s;
  }();
  return samples;
}

void BM_FitGyroBias(benchmark::State& state) {
  const auto& s = one_hour_at_1khz();
  for (auto _ : state) benchmark::DoNotOptimize(imutrack::fit_gyro_bias(s, 1e-3));
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(s.size()));
}
BENCHMARK(BM_FitGyroBias)->Name("fit_gyro_bias_1h_1kHz")->Unit(benchmark::kSecond)->Iterations(1);

void BM_StaticIntervals(benchmark::State& state) {
  const auto& s = one_hour_at_1khz();
  for (auto _ : state) benchmark::DoNotOptimize(imutrack::detect_static_intervals(s));
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(s.size()));
}
BENCHMARK(BM_StaticIntervals)
    ->Name("static_intervals_1h_1kHz")
    ->Unit(benchmark::kSecond)
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
