// VQF (its full C++ filter, double precision) over the same readings as tracker_modes_bench's
// rows, in the same process, built from its public source with the project's flags
// (scripts/fetch-reference-filters; CMake compiles it in when its source is found). VQF takes a
// fixed sample time, here the recording's mean interval; its parameters are its defaults.
//   vqf_6d / vqf_9d: VQF::update(gyr, acc[, mag])
#include <benchmark/benchmark.h>

#include <array>
#include <vector>

#include "broad07_readings.hpp"
#include "vqf.hpp"

namespace {

struct VqfReading {
  std::array<vqf_real_t, 3> gyro_rad_s, accel_m_s2, mag_uT;
};

std::array<vqf_real_t, 3> to_array(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

const std::vector<VqfReading>& readings() {
  static const auto converted = [] {
    std::vector<VqfReading> out;
    for (const auto& s : imutrack::bench::broad07()) {
      out.push_back({to_array(s.gyro_rad_s), to_array(*s.accel_m_s2), to_array(*s.mag_uT)});
    }
    return out;
  }();
  return converted;
}

void BM_Vqf(benchmark::State& state) {
  const bool nine_d = state.range(0) != 0;
  const auto& samples = imutrack::bench::broad07();
  const double mean_interval_s =
      (samples.back().t_s - samples.front().t_s) / static_cast<double>(samples.size() - 1);
  VQF vqf(mean_interval_s);
  const auto& in = readings();
  std::size_t k = 0;
  vqf_real_t quat[4];
  for (auto _ : state) {
    const VqfReading& r = in[k];
    if (nine_d) {
      vqf.update(r.gyro_rad_s.data(), r.accel_m_s2.data(), r.mag_uT.data());
      vqf.getQuat9D(quat);
    } else {
      vqf.update(r.gyro_rad_s.data(), r.accel_m_s2.data());
      vqf.getQuat6D(quat);
    }
    benchmark::DoNotOptimize(quat);
    if (++k == in.size()) k = 0;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Vqf)->Name("vqf_6d")->Arg(0);
BENCHMARK(BM_Vqf)->Name("vqf_9d")->Arg(1);

}  // namespace
