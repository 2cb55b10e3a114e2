// A gyro at the end of its range: which readings are flagged, what the tracker then does and
// does not learn, and a pendulum whose swing the gyro clips at ±10 rad/s.
#include "imutrack/tracker/gyro_saturation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "imutrack/replay/orientation_error.hpp"
#include "imutrack/tracker/tracker.hpp"
#include "support/synthetic_motion.hpp"

namespace imutrack {
namespace {

constexpr double kRadToDeg = 180 / std::numbers::pi;
constexpr double kClipRadS = 10;

bool flagged(const GyroSaturation& detector, GyroSaturationState& s, double x) {
  return detector.saturated(s, Eigen::Vector3d(x, 0.1, -0.2));
}

TEST(GyroSaturation, AFlatTopAtTheLargestReadingIsALimitAndASteadyTurnIsNot) {
  const GyroSaturation detector(0);
  GyroSaturationState s;
  EXPECT_FALSE(flagged(detector, s, 0.01));
  EXPECT_FALSE(flagged(detector, s, 0.01));  // a quiet sensor repeats itself
  EXPECT_FALSE(flagged(detector, s, 9.0));
  EXPECT_FALSE(flagged(detector, s, 10.0));  // a flat top is seen at its third reading
  EXPECT_FALSE(flagged(detector, s, 10.0));  // (a large reading repeated once is no limit)
  EXPECT_TRUE(flagged(detector, s, 10.0));
  EXPECT_TRUE(flagged(detector, s, 10.0));
  EXPECT_FALSE(flagged(detector, s, 9.5));
  EXPECT_FALSE(flagged(detector, s, 3.0));
  EXPECT_FALSE(flagged(detector, s, 3.0));  // a steady turn below the largest reading
  EXPECT_FALSE(flagged(detector, s, -10.0));
  EXPECT_FALSE(flagged(detector, s, -10.0));
  EXPECT_TRUE(flagged(detector, s, -10.0));  // the limit's mirror
}

TEST(GyroSaturation, TheDevicesRangeFlagsEveryReadingAtIt) {
  const GyroSaturation detector(kClipRadS);
  GyroSaturationState s;
  EXPECT_FALSE(flagged(detector, s, 9.9));
  EXPECT_TRUE(flagged(detector, s, 9.995));  // within 0.1% of the full scale
  EXPECT_TRUE(flagged(detector, s, -10.0));
}

struct PendulumRun {
  double inclination_deg = 0, heading_deg = 0;  ///< the largest errors after the first 5 s
  std::size_t clipped = 0, cuts = 0;            ///< readings at ±10 rad/s, and runs of them
  std::size_t flat_tops = 0;  ///< readings that end kFlatTopReadings at the clip on an axis
  std::size_t saturated = 0;  ///< flagged gyro_saturated
  std::size_t uncertain = 0;  ///< flagged heading_uncertain
  std::size_t uncertain_before_first_cut = 0;
  std::size_t samples = 0, first_cut = 0;  ///< the index of the first clipped reading
  double bias_deg_s = 0;                   ///< the learned bias at the end (the gyro has none)
};

PendulumRun track_pendulum(TrackingMode mode, double clip_rad_s, double range_rad_s = 0) {
  const testing::PendulumMotion motion;  // 12 rad/s at the bottom of each swing
  TrackerParams params;
  params.mode = mode;
  params.integrator = IntegratorOrder::second;  // a pendulum that spins is a coning motion
  params.initial_orientation = motion.orientation(0);
  params.gyro_range_rad_s = range_rad_s;
  Tracker tracker(params);
  PendulumRun run;
  bool in_cut = false;
  unsigned run_length[3] = {0, 0, 0};  // the log's first sample is not integrated, so not counted
  for (const ImuSample& s : testing::pendulum_samples(motion, 100, 120, clip_rad_s)) {
    const Estimate& e = tracker.update(s);
    // At the limit: cut, or (with the range known) within its tolerance of it.
    const double limit =
        range_rad_s > 0 ? range_rad_s * (1 - GyroSaturation::kRangeTolerance) : clip_rad_s;
    const bool clipped = clip_rad_s > 0 && s.gyro_rad_s.cwiseAbs().maxCoeff() >= limit;
    // The readings a flat top can be seen at: the third of a run at the clip on some axis on.
    bool third = false;
    for (int i = 0; i < 3; ++i) {
      run_length[i] = std::abs(s.gyro_rad_s[i]) >= clip_rad_s && clip_rad_s > 0 && run.samples > 0
                          ? run_length[i] + 1
                          : 0;
      third = third || run_length[i] >= GyroSaturation::kFlatTopReadings;
    }
    run.flat_tops += third;
    run.clipped += clipped;
    if (clipped && run.cuts == 0) run.first_cut = run.samples;
    ++run.samples;
    run.cuts += clipped && !in_cut;
    in_cut = clipped;
    run.saturated += (e.status & kStatusGyroSaturated) != 0;
    const bool uncertain = (e.status & kStatusHeadingUncertain) != 0;
    run.uncertain += uncertain;
    run.uncertain_before_first_cut += uncertain && run.cuts == 0;
    if (s.t_s < 5) continue;
    const OrientationError err = orientation_error(e.q, motion.orientation(s.t_s));
    run.inclination_deg = std::max(run.inclination_deg, err.inclination_rad * kRadToDeg);
    run.heading_deg = std::max(run.heading_deg, err.heading_rad * kRadToDeg);
  }
  run.bias_deg_s = tracker.gyro_bias_rad_s().norm() * kRadToDeg;
  return run;
}

TEST(GyroSaturation, APendulumClippedAtTenRadPerSecondIsFlaggedAndStaysBounded) {
  const PendulumRun clean6 = track_pendulum(TrackingMode::six_d, 0);
  EXPECT_EQ(clean6.saturated, 0u);
  EXPECT_EQ(clean6.uncertain, 0u);
  const PendulumRun clipped6 = track_pendulum(TrackingMode::six_d, kClipRadS);
  ASSERT_GT(clipped6.cuts, 250u);  // two a swing, 3-7 readings each
  // All but the first two of each axis's cut (a flat top is seen at its third reading), and the
  // log's very first (at the bottom of a swing), which starts the stream and is not integrated.
  EXPECT_EQ(clipped6.saturated, clipped6.flat_tops);
  EXPECT_GT(clipped6.saturated, clipped6.clipped / 3);
  // Measured: 6.3° where the unclipped swing is 1.3°, from the 6th second to the 120th.
  EXPECT_LT(clipped6.inclination_deg, 7.5);
  EXPECT_LT(clean6.inclination_deg, 1.5);
  // Nothing measures a 6D heading: from the first cut on, every estimate says it is uncertain.
  EXPECT_EQ(clipped6.uncertain_before_first_cut, 0u);
  // (the flag is the correction's: it comes with the block after the first flagged reading)
  EXPECT_GE(clipped6.uncertain, clipped6.samples - clipped6.first_cut - 8);

  const PendulumRun clipped9 = track_pendulum(TrackingMode::nine_d, kClipRadS);
  EXPECT_LT(clipped9.heading_deg, 3.0);  // measured 2.4°: the field holds it
  EXPECT_EQ(clipped9.uncertain, 0u);
  const PendulumRun ranged = track_pendulum(TrackingMode::nine_d, kClipRadS, kClipRadS);
  EXPECT_EQ(ranged.saturated, ranged.clipped - 1);  // with the range known, every one
}

// A sensor spun about a horizontal axis at 15 rad/s for 20 s, its gyro cut at 10: the
// accelerometer's up turns half as fast again as the gyro says. Learned from, that reads as a
// bias (0.17 °/s, measured with the rule taken out); no bias is learned from a cut reading.
TEST(GyroSaturation, NoBiasIsLearnedFromACutReading) {
  TrackerParams params;
  params.mode = TrackingMode::six_d;
  Tracker tracker(params);
  for (int k = 0; k <= 2000; ++k) {
    const double t = k / 100.0;
    ImuSample s;
    s.t_s = t;
    // Spun up at 150 rad/s² to 15 rad/s; the rate as each interval's mean, and its integral.
    const double angle = t < 0.1 ? 75 * t * t : 0.75 + 15 * (t - 0.1);
    const double t0 = std::max(t - 0.01, 0.0);
    const double before = t0 < 0.1 ? 75 * t0 * t0 : 0.75 + 15 * (t0 - 0.1);
    const double rate = k == 0 ? 0 : (angle - before) / 0.01;
    s.gyro_rad_s = Eigen::Vector3d(std::min(rate, kClipRadS), 0, 0);
    s.accel_m_s2 =
        Eigen::AngleAxisd(-angle, Eigen::Vector3d::UnitX()) * Eigen::Vector3d(0, 0, 9.81);
    tracker.update(s);
  }
  EXPECT_LT(tracker.gyro_bias_rad_s().norm() * kRadToDeg, 0.01);
}

}  // namespace
}  // namespace imutrack
