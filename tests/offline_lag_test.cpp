// The offline smoother in bounded memory: its zero-phase filters hand a sample on once they have
// looked SmoothingLag::time_constants of their τ past it, instead of from the log's end. What that
// costs against the whole log is what the windows' start has left at the lag (e⁻¹⁰ by default);
// what it saves is that the windows hold the lag, whatever the log's length.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "imutrack/tracker/forward_backward_smoother.hpp"
#include "imutrack/tracker/s3.hpp"
#include "support/synthetic_motion.hpp"

namespace imutrack {
namespace {

using Eigen::Vector3d;

constexpr double kRateHz = 100;
constexpr double kDeg = 180 / std::numbers::pi;

// The whole log at once: a lag no log reaches, windows as long as the log.
constexpr SmoothingLag kWholeLog{std::numeric_limits<double>::infinity(),
                                 std::numeric_limits<std::size_t>::max()};

// A sensor coning for duration_s with a gyro bias and noise on every axis, gravity and the field;
// a few refused rows (a non-finite rate, a time that goes back) along the way.
std::vector<ImuSample> coning_log(double duration_s) {
  const testing::ConingMotion motion{.half_cone_rad = 0.3, .cone_rate_rad_s = 0.4};
  std::vector<ImuSample> samples = testing::coning_samples(motion, kRateHz, duration_s);
  testing::add_gravity_and_field(motion, samples);
  std::mt19937 rng(11);
  std::normal_distribution<double> gyro(0, 0.003), accel(0, 0.05), mag(0, 0.4);
  const Vector3d bias(0.006, -0.004, 0.002);  // rad/s
  for (ImuSample& s : samples) {
    s.gyro_rad_s += bias + Vector3d(gyro(rng), gyro(rng), gyro(rng));
    *s.accel_m_s2 += Vector3d(accel(rng), accel(rng), accel(rng));
    *s.mag_uT += Vector3d(mag(rng), mag(rng), mag(rng));
  }
  for (std::size_t k = 5000; k < samples.size(); k += 17000) {
    samples[k].gyro_rad_s.x() = std::numeric_limits<double>::quiet_NaN();
    samples[k + 1].t_s = samples[k - 1].t_s - 0.5;
  }
  return samples;
}

TrackerParams nine_d() {
  TrackerParams params;
  params.mode = TrackingMode::nine_d;
  return params;
}

// The largest angle between two runs' orientations, degrees (2·dist, eq. 2.9).
double largest_difference_deg(const SmoothedRun& a, const SmoothedRun& b) {
  double largest = 0;
  for (std::size_t k = 0; k < a.estimates.size(); ++k) {
    largest = std::max(largest, 2 * s3::dist(a.estimates[k].q, b.estimates[k].q) * kDeg);
  }
  return largest;
}

TEST(OfflineLag, HandsOutWhatTheWholeLogGivesToBelowAMillidegree) {
  const std::vector<ImuSample> samples = coning_log(1200);  // six of the heading's lags
  const SmoothedRun whole = smooth_forward_backward(samples, nine_d(), kWholeLog);
  const SmoothedRun lagged = smooth_forward_backward(samples, nine_d());
  ASSERT_EQ(lagged.estimates.size(), samples.size());
  EXPECT_LT(largest_difference_deg(lagged, whole), 1e-3);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    ASSERT_EQ(lagged.estimates[k].status, whole.estimates[k].status) << "sample " << k;
    ASSERT_EQ(lagged.estimates[k].bias_rad_s, whole.estimates[k].bias_rad_s) << "sample " << k;
    ASSERT_EQ(lagged.estimates[k].sequence, k);
  }
  // A lag of one τ leaves e⁻¹ of where the backward filters started: the comparison above sees it.
  const SmoothedRun short_lag = smooth_forward_backward(samples, nine_d(), {.time_constants = 1});
  EXPECT_GT(largest_difference_deg(short_lag, whole), 10 * 1e-3);
}

TEST(OfflineLag, TheWindowsHoldTheLagWhateverTheLogsLength) {
  const SmoothedRun shorter = smooth_forward_backward(coning_log(1200), nine_d());
  const SmoothedRun longer = smooth_forward_backward(coning_log(3600), nine_d());
  // Force: windows of 4 lags of 10 τ_accel; heading: 2 of 10 τ_mag; each a chunk (512) over.
  const DriftCorrectionParams p;
  const double window_s = 4 * 10 * p.tau_accel_s + 2 * 10 * p.tau_mag_s;
  const auto bound = static_cast<std::size_t>(window_s * kRateHz) + 2 * 512;
  EXPECT_LE(longer.peak_window_samples, bound);
  EXPECT_EQ(longer.peak_window_samples, shorter.peak_window_samples);
  // Whole, the windows hold the log.
  const std::vector<ImuSample> samples = coning_log(1200);
  EXPECT_GE(smooth_forward_backward(samples, nine_d(), kWholeLog).peak_window_samples,
            samples.size());
}

TEST(OfflineLag, NoWindowHoldsMoreThanItsLimitAtAnyRate) {
  const std::vector<ImuSample> samples = coning_log(1200);
  const SmoothedRun capped =
      smooth_forward_backward(samples, nine_d(), {.max_window_samples = 3000});
  EXPECT_LE(capped.peak_window_samples, 2 * 3000u);
  ASSERT_EQ(capped.estimates.size(), samples.size());
  for (std::size_t k = 0; k < samples.size(); ++k) ASSERT_EQ(capped.estimates[k].sequence, k);
}

// The lag is measured on the latest finite time: a log whose first row has none (refused) is
// smoothed as any other.
TEST(OfflineLag, ARowWithoutATimeAtTheStartChangesNothingElse) {
  std::vector<ImuSample> samples = coning_log(1200);
  samples.front().t_s = std::numeric_limits<double>::quiet_NaN();
  const SmoothedRun whole = smooth_forward_backward(samples, nine_d(), kWholeLog);
  const SmoothedRun lagged = smooth_forward_backward(samples, nine_d());
  EXPECT_LT(largest_difference_deg(lagged, whole), 1e-3);
  EXPECT_LE(lagged.peak_window_samples,
            smooth_forward_backward(coning_log(1200), nine_d()).peak_window_samples);
}

TEST(OfflineLag, SixDHasNoHeadingWindow) {
  TrackerParams params;
  params.mode = TrackingMode::six_d;
  const std::vector<ImuSample> samples = coning_log(600);
  const SmoothedRun whole = smooth_forward_backward(samples, params, kWholeLog);
  const SmoothedRun lagged = smooth_forward_backward(samples, params);
  EXPECT_LT(largest_difference_deg(lagged, whole), 1e-3);
  EXPECT_LE(lagged.peak_window_samples,
            static_cast<std::size_t>(4 * 10 * DriftCorrectionParams{}.tau_accel_s * kRateHz) + 512);
}

}  // namespace
}  // namespace imutrack
