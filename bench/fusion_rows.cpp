// x-io Fusion's AHRS over the same readings as tracker_modes_bench's rows, in the same process,
// built from its public source with the project's flags (scripts/fetch-reference-filters; CMake
// compiles it in when its source is found). Its own settings are the ones its "Advanced" example
// recommends; the readings are converted to its units (deg/s, g) before the timing, and the
// interval of each sample is set from the recording's times, as imutrack takes it.
//   fusion_6d / fusion_9d: FusionAhrsSetSamplePeriod + FusionAhrsUpdate[NoMagnetometer]
//   fusion_bias_6d / _9d:  the same after FusionBiasUpdate, its gyro offset estimate (the
//                          counterpart of imutrack's bias estimate, which its 6D/9D always run)
//   fusion_bare_6d / _9d:  the least Fusion does: its default settings (no rejection, no
//                          gyro range) and the fixed sample period, so no FusionAhrsSetSamplePeriod
#include <benchmark/benchmark.h>

#include <numbers>
#include <vector>

#include "Fusion.h"
#include "broad07_readings.hpp"

namespace {

struct FusionReading {
  FusionVector gyro_deg_s;
  FusionVector accel_g;
  FusionVector mag_uT;
  float dt_s;
};

FusionVector to_fusion(const Eigen::Vector3d& v, double scale) {
  return FusionVector{.axis = {.x = static_cast<float>(v.x() * scale),
                               .y = static_cast<float>(v.y() * scale),
                               .z = static_cast<float>(v.z() * scale)}};
}

const std::vector<FusionReading>& readings() {
  static const auto converted = [] {
    constexpr double kDegPerRad = 180.0 / std::numbers::pi;
    constexpr double kGPerMs2 = 1.0 / 9.80665;
    const auto& samples = imutrack::bench::broad07();
    std::vector<FusionReading> out;
    out.reserve(samples.size());
    for (std::size_t k = 0; k < samples.size(); ++k) {
      const auto& s = samples[k];
      const double dt_s = k == 0 ? samples[1].t_s - samples[0].t_s : s.t_s - samples[k - 1].t_s;
      out.push_back({to_fusion(s.gyro_rad_s, kDegPerRad), to_fusion(*s.accel_m_s2, kGPerMs2),
                     to_fusion(*s.mag_uT, 1.0), static_cast<float>(dt_s)});
    }
    return out;
  }();
  return converted;
}

constexpr float kSampleRateHz = 286;  // BROAD 07's

void BM_Fusion(benchmark::State& state) {
  const bool nine_d = state.range(0) != 0;
  const bool with_bias = state.range(1) != 0;
  const bool bare = state.range(2) != 0;
  const auto& in = readings();

  FusionAhrs ahrs;
  FusionAhrsInitialise(&ahrs);
  const FusionAhrsSettings recommended = {
      .sampleRate = kSampleRateHz,
      .convention = FusionConventionNwu,
      .gain = 0.5f,
      .gyroscopeRange = 2000.0f,       // deg/s
      .accelerationRejection = 10.0f,  // deg
      .magneticRejection = 10.0f,      // deg
      .rejectionTimeout = 5.0f,        // s
  };
  FusionAhrsSettings defaults = fusionAhrsDefaultSettings;
  defaults.sampleRate = kSampleRateHz;
  FusionAhrsSetSettings(&ahrs, bare ? &defaults : &recommended);
  FusionBias bias;
  FusionBiasInitialise(&bias);
  FusionBiasSettings bias_settings = fusionBiasDefaultSettings;
  bias_settings.sampleRate = kSampleRateHz;
  FusionBiasSetSettings(&bias, &bias_settings);

  std::size_t k = 0;
  for (auto _ : state) {
    const FusionReading& r = in[k];
    const FusionVector gyro = with_bias ? FusionBiasUpdate(&bias, r.gyro_deg_s) : r.gyro_deg_s;
    if (!bare) FusionAhrsSetSamplePeriod(&ahrs, r.dt_s);
    if (nine_d) {
      FusionAhrsUpdate(&ahrs, gyro, r.accel_g, r.mag_uT);
    } else {
      FusionAhrsUpdateNoMagnetometer(&ahrs, gyro, r.accel_g);
    }
    benchmark::DoNotOptimize(ahrs.quaternion);
    if (++k == in.size()) k = 0;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Fusion)->Name("fusion_6d")->Args({0, 0, 0});
BENCHMARK(BM_Fusion)->Name("fusion_9d")->Args({1, 0, 0});
BENCHMARK(BM_Fusion)->Name("fusion_bias_6d")->Args({0, 1, 0});
BENCHMARK(BM_Fusion)->Name("fusion_bias_9d")->Args({1, 1, 0});
BENCHMARK(BM_Fusion)->Name("fusion_bare_6d")->Args({0, 0, 1});
BENCHMARK(BM_Fusion)->Name("fusion_bare_9d")->Args({1, 0, 1});

}  // namespace
