// Overlapping Allan deviation of 10⁷ samples (one axis), at log-spaced τ, 10 per decade.
//   build/bench/allan_bench
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "imutrack/calibration/allan_deviation.hpp"

namespace {

void BM_AllanTenMillion(benchmark::State& state) {
  std::vector<double> rate(10'000'000);
  std::mt19937 rng(1);
  std::normal_distribution<double> n(0.0, 0.002);
  for (auto& x : rate) x = n(rng);
  const auto m = imutrack::log_spaced_cluster_sizes(rate.size());
  for (auto _ : state) {
    benchmark::DoNotOptimize(imutrack::overlapping_allan_deviation(rate, 0.001, m));
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(rate.size()));
  state.counters["cluster_times"] = static_cast<double>(m.size());
}
BENCHMARK(BM_AllanTenMillion)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
