// ns per sample of one integration step, for the two orders of GyroIntegrator and for the usual
// alternatives. Each step depends on the previous orientation, as in a real stream, so the figures
// include the dependent chain of quaternion products.
//   build/bench/integrator_bench
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "imutrack/tracker/gyro_integrator.hpp"
#include "imutrack/tracker/tracker.hpp"

namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr double kDt = 1.0 / 285.714;  // BROAD's sample period, s

// Rates like a hand-held rotation: a few rad/s on every axis.
const std::vector<Vector3d>& rates() {
  static const std::vector<Vector3d> r = [] {
    std::mt19937 rng(1);
    std::normal_distribution<double> n(0.0, 2.0);
    std::vector<Vector3d> v(4096);
    for (auto& w : v) w = Vector3d(n(rng), n(rng), n(rng));
    return v;
  }();
  return r;
}

template <imutrack::IntegratorOrder Order>
void BM_ExpMapStep(benchmark::State& state) {
  const auto& w = rates();
  imutrack::GyroIntegrator integrator(Order);
  std::size_t k = 0;
  for (auto _ : state) {
    integrator.step(w[k], kDt);
    k = (k + 1) & (w.size() - 1);
  }
  benchmark::DoNotOptimize(integrator.orientation());
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ExpMapStep<imutrack::IntegratorOrder::first>)->Name("first_order_exp_map");
BENCHMARK(BM_ExpMapStep<imutrack::IntegratorOrder::second>)->Name("second_order_coning");

// The textbook exp-map step with libm's sqrt, sin and cos: what the series in s3::exp replaces.
void BM_LibmExpStep(benchmark::State& state) {
  const auto& w = rates();
  Quaterniond q = Quaterniond::Identity();
  std::size_t k = 0;
  for (auto _ : state) {
    const Vector3d half = w[k] * (kDt / 2);
    const double n = half.norm();
    const double s = n > 0 ? std::sin(n) / n : 1.0;
    q = q * Quaterniond(std::cos(n), s * half.x(), s * half.y(), s * half.z());
    k = (k + 1) & (w.size() - 1);
  }
  benchmark::DoNotOptimize(q);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_LibmExpStep)->Name("libm_exp_map");

// Euler's method on q̇ = ½ q ω (eq. 2.5) with renormalisation: cheap, and wrong by O(Δt²) per step.
void BM_NaiveEulerStep(benchmark::State& state) {
  const auto& w = rates();
  Quaterniond q = Quaterniond::Identity();
  std::size_t k = 0;
  for (auto _ : state) {
    const Quaterniond dq = q * Quaterniond(0, w[k].x(), w[k].y(), w[k].z());
    q.coeffs() += 0.5 * kDt * dq.coeffs();
    q.normalize();
    k = (k + 1) & (w.size() - 1);
  }
  benchmark::DoNotOptimize(q);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_NaiveEulerStep)->Name("naive_euler");

void BM_AngleAxisStep(benchmark::State& state) {
  const auto& w = rates();
  Quaterniond q = Quaterniond::Identity();
  std::size_t k = 0;
  for (auto _ : state) {
    const double angle = w[k].norm() * kDt;
    q = q * Quaterniond(Eigen::AngleAxisd(angle, w[k] / w[k].norm()));
    k = (k + 1) & (w.size() - 1);
  }
  benchmark::DoNotOptimize(q);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_AngleAxisStep)->Name("eigen_angle_axis");

// The whole per-sample path of the tracker: checks, calibration, step, estimate.
void BM_TrackerUpdate(benchmark::State& state) {
  const auto& w = rates();
  imutrack::TrackerParams params;
  params.gyro_bias_rad_s = Vector3d(3.5e-3, 2.1e-3, -4.0e-3);
  imutrack::Tracker tracker(params);
  imutrack::ImuSample sample;
  std::size_t k = 0;
  for (auto _ : state) {
    sample.t_s += kDt;
    sample.gyro_rad_s = w[k];
    benchmark::DoNotOptimize(tracker.update(sample));
    k = (k + 1) & (w.size() - 1);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_TrackerUpdate)->Name("tracker_update");

}  // namespace

BENCHMARK_MAIN();
