// The tracker's parameters are what it was given, its state what it learned: state() copies the
// state out, set_state() continues from it exactly, reset() forgets it, and nothing the tracker
// does writes into its parameters (tracker_state.hpp).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "imutrack/logs/sample_log_reader.hpp"
#include "imutrack/tracker/tracker.hpp"

namespace imutrack {
namespace {

// BROAD 07: rests, fast turns and a magnetometer, so that every filter of the state (the bias at
// rest and while moving, the heading's two states, the magnetic reference) has learned something.
const std::vector<ImuSample>& broad07() {
  static const std::vector<ImuSample> samples = read_sample_log(
      std::string(IMUTRACK_SOURCE_DIR) + "/recordings/broad/07_undisturbed_fast_rotation_B.csv.gz");
  return samples;
}

TrackerParams nine_d() {
  TrackerParams params;
  params.mode = TrackingMode::nine_d;
  params.gyro_bias_rad_s = Eigen::Vector3d(0.001, -0.002, 0.003);
  // Not a divisor of the 2.5 ms sample period: the blocks' lengths vary, and the gains' interval
  // is part of the state that must carry over.
  params.drift.correction_period_s = 0.0333;
  return params;
}

void expect_same(const Estimate& a, const Estimate& b, std::size_t k) {
  ASSERT_EQ(a.t_s, b.t_s) << k;
  ASSERT_EQ(a.q.coeffs(), b.q.coeffs()) << k;
  ASSERT_EQ(a.bias_rad_s, b.bias_rad_s) << k;
  ASSERT_EQ(a.bias_sigma_rad_s, b.bias_sigma_rad_s) << k;
  ASSERT_EQ(a.gyro_scale_error, b.gyro_scale_error) << k;
  ASSERT_EQ(a.status, b.status) << k;
  ASSERT_EQ(a.sequence, b.sequence) << k;
}

TEST(TrackerState, ATrackerSetToAnotherOnesStateContinuesExactlyAsItWould) {
  const auto& samples = broad07();
  const std::size_t half = samples.size() / 2;
  Tracker through(nine_d());
  for (std::size_t k = 0; k < half; ++k) through.update(samples[k]);
  Tracker resumed(nine_d());
  resumed.set_state(through.state());
  EXPECT_EQ(resumed.mode(), TrackingMode::nine_d);
  EXPECT_EQ(resumed.counters().samples, half);
  for (std::size_t k = half; k < samples.size(); ++k)
    expect_same(through.update(samples[k]), resumed.update(samples[k]), k);
}

TEST(TrackerState, LearningNeverWritesIntoTheParameters) {
  const TrackerParams given = nine_d();
  Tracker tracker(given);
  for (const auto& s : broad07()) tracker.update(s);
  // BROAD 07's gyro has a bias of a few tenths of a degree per second: it was learned ...
  EXPECT_GT((tracker.gyro_bias_rad_s() - given.gyro_bias_rad_s).norm(), 1e-3);
  EXPECT_EQ(tracker.state().gyro_bias_rad_s, tracker.gyro_bias_rad_s());
  EXPECT_EQ(tracker.state().bias_seed_rad_s, given.gyro_bias_rad_s);
  // ... into the state alone.
  EXPECT_EQ(tracker.params().gyro_bias_rad_s, given.gyro_bias_rad_s);
  tracker.set_gyro_bias(Eigen::Vector3d(0.01, 0.02, 0.03));
  EXPECT_EQ(tracker.params().gyro_bias_rad_s, given.gyro_bias_rad_s);
  EXPECT_EQ(tracker.gyro_bias_rad_s(), Eigen::Vector3d(0.01, 0.02, 0.03));
}

TEST(TrackerState, ResetGivesTheStateOfANewTracker) {
  const auto& samples = broad07();
  Tracker used(nine_d());
  for (const auto& s : samples) used.update(s);
  used.reset();
  EXPECT_FALSE(used.started());
  EXPECT_EQ(used.counters().samples, 0u);
  EXPECT_EQ(used.gyro_bias_rad_s(), nine_d().gyro_bias_rad_s);
  Tracker fresh(nine_d());
  for (std::size_t k = 0; k < samples.size(); k += 7)
    expect_same(used.update(samples[k]), fresh.update(samples[k]), k);
}

TEST(TrackerState, TheStateCarriesWhatEachFilterLearned) {
  Tracker tracker(nine_d());
  const TrackerState before = tracker.state();
  for (const auto& s : broad07()) tracker.update(s);
  const TrackerState after = tracker.state();
  EXPECT_TRUE(after.started);
  EXPECT_EQ(after.counters.samples, broad07().size());
  EXPECT_NE(after.integrator.q.coeffs(), before.integrator.q.coeffs());
  EXPECT_NE(after.correction.bias.offset_rad_s, before.correction.bias.offset_rad_s);
  EXPECT_LT(after.correction.bias.variance, before.correction.bias.variance);
  EXPECT_NE(after.correction.rest.gyro_noise_variance, before.correction.rest.gyro_noise_variance);
  EXPECT_TRUE(after.correction.mag_reference.valid);
  EXPECT_NE(after.correction.heading.scale_error, 0.0);
  EXPECT_NEAR(after.correction.gains_interval_s, 0.0333, 0.0025);
}

}  // namespace
}  // namespace imutrack
