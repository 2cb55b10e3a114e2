// `calibrate bias` on one hour at 1 kHz (3.6 M synthetic samples at rest): static detection and
// the robust Ceres fit, each timed. `calibrate multipos` on the bundled Xsens recording (511 s at
// 100 Hz, 38 poses): the whole calibration, and the gyro fit alone.
//   build/bench/calibration_bench
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "imutrack/calibration/gyro_bias_fit.hpp"
#include "imutrack/calibration/multi_position_calibration.hpp"
#include "imutrack/calibration/static_intervals.hpp"
#include "imutrack/logs/sample_log_reader.hpp"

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

imutrack::MultiPositionParams xsens_params() {
  imutrack::MultiPositionParams p;
  p.gravity_m_s2 = 9.81744;
  p.raw_counts = true;
  p.static_detection.initial_rest_s = 50;
  return p;
}

const std::vector<imutrack::ImuSample>& xsens_recording() {
  static const auto samples = imutrack::read_sample_log(
      std::string(IMUTRACK_SOURCE_DIR) + "/recordings/imu_tk_xsens/xsens_raw_counts.csv.gz");
  return samples;
}

void BM_MultiPositionXsens(benchmark::State& state) {
  const auto& s = xsens_recording();
  const auto params = xsens_params();
  for (auto _ : state) benchmark::DoNotOptimize(imutrack::calibrate_multi_position(s, params));
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(s.size()));
}
BENCHMARK(BM_MultiPositionXsens)->Name("multipos_xsens_511s")->Unit(benchmark::kMillisecond);

// The gyro fit alone, from the nominal scale (so the search is not timed).
void BM_GyroPoseFitXsens(benchmark::State& state) {
  const auto& s = xsens_recording();
  const auto c = imutrack::calibrate_multi_position(s, xsens_params());
  std::vector<imutrack::PoseTransition> transitions;
  for (std::size_t i = 0; i + 1 < c.intervals.size(); ++i) {
    const auto up = [&](std::size_t k) {
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (std::size_t j = c.intervals[k].begin; j < c.intervals[k].end; ++j) {
        sum += *s[j].accel_m_s2;
      }
      return c.accel.model
          .correct(sum / static_cast<double>(c.intervals[k].end - c.intervals[k].begin))
          .normalized();
    };
    transitions.push_back({c.intervals[i].end, c.intervals[i + 1].begin, up(i), up(i + 1)});
  }
  for (auto _ : state) {
    benchmark::DoNotOptimize(imutrack::fit_gyro_to_poses(s, transitions, c.gyro_bias.bias_rad_s,
                                                         Eigen::Matrix3d::Identity() / 6258));
  }
}
BENCHMARK(BM_GyroPoseFitXsens)->Name("gyro_pose_fit_xsens")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
