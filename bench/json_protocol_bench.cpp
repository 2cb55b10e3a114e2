// The daemon's per-sample cost of its protocol: one ATT line formatted into the fixed buffer
// (fmt, no allocation), for an estimate of a moving sensor, and one ?DEVICE-style reply built
// with nlohmann-json (per request, not per sample).
//   build/bench/json_protocol_bench
#include <benchmark/benchmark.h>

#include <cstdint>

#include "imutrack/daemon/json_protocol.hpp"
#include "imutrack/tracker/s3.hpp"

namespace {

imutrack::Estimate moving_estimate() {
  imutrack::Estimate e;
  e.t_s = 1234.567891;
  e.q = imutrack::s3::exp<double>(Eigen::Vector3d(0.3, -1.2, 2.1));
  e.omega_rad_s = {0.512345, -1.234567, 0.000321};
  e.bias_rad_s = {0.0034579, 0.0019396, -0.0039495};
  e.bias_sigma_rad_s = 0.0001559;
  e.inclination_error_deg = 0.0627;
  e.heading_error_deg = -2.7215;
  e.status = 256;
  e.sequence = 123456789;
  return e;
}

void BM_FormatAtt(benchmark::State& state) {
  imutrack::Estimate e = moving_estimate();
  char line[imutrack::daemon::kMaxLineBytes];
  for (auto _ : state) {
    benchmark::DoNotOptimize(imutrack::daemon::format_estimate(line, "ATT", e));
    benchmark::ClobberMemory();
    ++e.sequence;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FormatAtt)->Name("format_att");

void BM_DeviceStyleReply(benchmark::State& state) {
  for (auto _ : state) {
    const imutrack::daemon::Reply r{{"class", "DEVICE"},
                                    {"path", "/dev/ttyUSB0"},
                                    {"rate_hz", 100.02},
                                    {"samples", std::uint64_t{123456789}},
                                    {"decoder", {{"frames", 123}, {"checksum_errors", 0}}}};
    benchmark::DoNotOptimize(imutrack::daemon::to_line(r));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_DeviceStyleReply)->Name("device_style_reply");

}  // namespace

BENCHMARK_MAIN();
