#include "imutrack/tracker/tracker.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "imutrack/tracker/euler_angles.hpp"
#include "imutrack/tracker/forward_backward_smoother.hpp"
#include "imutrack/tracker/gravity_alignment.hpp"
#include "support/synthetic_motion.hpp"

namespace imutrack {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

ImuSample gyro_sample(double t, const Vector3d& gyro) {
  ImuSample s;
  s.t_s = t;
  s.gyro_rad_s = gyro;
  return s;
}

TEST(Tracker, SubtractsTheBiasAndAppliesTheGyroMatrix) {
  TrackerParams params;
  params.gyro_bias_rad_s = Vector3d(0.01, -0.02, 0.03);
  params.gyro_matrix = Eigen::Vector3d(2.0, 1.0, 0.5).asDiagonal();
  Tracker tracker(params);
  const Vector3d raw(0.11, 0.18, 0.43);
  tracker.update(gyro_sample(0.0, raw));
  const Estimate& e = tracker.update(gyro_sample(0.5, raw));
  const Vector3d omega = params.gyro_matrix * (raw - params.gyro_bias_rad_s);
  EXPECT_LT((e.omega_rad_s - omega).norm(), 1e-15);
  EXPECT_EQ(e.bias_rad_s, params.gyro_bias_rad_s);
  EXPECT_LT(s3::rotation_angle(e.q, s3::exp_half<double>(omega * 0.25)), 1e-14);
}

TEST(Tracker, IntervalsComeFromTheSampleTimesNotAnAssumedRate) {
  // Jittered timestamps (±40 %) and a steady turn: the result must be exact all the same.
  const auto times = testing::jittered_times(5000, 0.01, 0.4, 0, 0.0, 3);
  const Vector3d omega(0.2, 0.5, -0.3);
  Tracker tracker;
  for (double t : times) tracker.update(gyro_sample(t, omega));
  const Quaterniond expected = s3::exp_half<double>(omega * (times.back() - times.front()) / 2);
  EXPECT_LT(s3::rotation_angle(tracker.estimate().q, expected), 1e-12);
  EXPECT_EQ(tracker.counters().integrated, times.size() - 1);
}

TEST(Tracker, InitialOrientationFromGravityHasYawZeroAndLevelsTheAccelerometer) {
  const Quaterniond tilt = quaternion_from_euler_zyx<double>({0.3, -0.2, 0.0});
  ImuSample s = gyro_sample(0.0, Vector3d::Zero());
  // At rest the accelerometer reads world up (+g) in body coordinates: q⁻¹ (0,0,g).
  s.accel_m_s2 = tilt.conjugate() * Vector3d(0, 0, 9.81);
  Tracker tracker;
  const Estimate& e = tracker.update(s);
  EXPECT_EQ(e.status, kStatusFirstSample);
  EXPECT_LT(s3::rotation_angle(e.q, tilt), 1e-12);
  EXPECT_NEAR(euler_angles_zyx(e.q).yaw_rad, 0.0, 1e-12);
  EXPECT_LT((e.q * *s.accel_m_s2 - Vector3d(0, 0, 9.81)).norm(), 1e-12);
}

TEST(Tracker, ExplicitInitialOrientationWinsOverGravity) {
  TrackerParams params;
  params.initial_orientation = s3::exp_half<double>(Vector3d(0.1, 0.2, 0.3));
  ImuSample s = gyro_sample(0.0, Vector3d::Zero());
  s.accel_m_s2 = Vector3d(1, 2, 3);
  Tracker tracker(params);
  EXPECT_LT(s3::rotation_angle(tracker.update(s).q, *params.initial_orientation), 1e-15);
}

TEST(Tracker, WithoutAccelerometerStartsAtIdentity) {
  Tracker tracker;
  EXPECT_EQ(tracker.update(gyro_sample(0.0, Vector3d(1, 1, 1))).q.coeffs(),
            Quaterniond::Identity().coeffs());
  EXPECT_FALSE(orientation_from_gravity(Vector3d(kNan, 0, 1)).has_value());
  EXPECT_FALSE(orientation_from_gravity(Vector3d::Zero()).has_value());
}

TEST(Tracker, RefusesNonFiniteSamplesWithoutTouchingTheState) {
  Tracker tracker;
  const Vector3d omega(0.0, 0.0, 1.0);
  tracker.update(gyro_sample(0.0, omega));
  tracker.update(gyro_sample(0.1, omega));
  const Estimate before = tracker.estimate();
  for (const auto& bad : {gyro_sample(0.2, Vector3d(kNan, 0, 0)),
                          gyro_sample(0.2, Vector3d(0, std::numeric_limits<double>::infinity(), 0)),
                          gyro_sample(kNan, omega)}) {
    const Estimate& e = tracker.update(bad);
    EXPECT_EQ(e.status, kStatusRejectedNonFinite);
    EXPECT_EQ(e.q.coeffs(), before.q.coeffs());
    EXPECT_EQ(e.t_s, before.t_s);
  }
  // The next good sample integrates from the last good one, over 0.2 s.
  const Estimate& e = tracker.update(gyro_sample(0.3, omega));
  EXPECT_EQ(e.status, 0u);
  EXPECT_LT(s3::rotation_angle(e.q, s3::exp_half<double>(omega * 0.3 / 2)), 1e-14);
  EXPECT_EQ(tracker.counters().rejected_non_finite, 3u);
  EXPECT_EQ(e.sequence, 5u);
}

TEST(Tracker, RefusesTimeThatDoesNotAdvance) {
  Tracker tracker;
  const Vector3d omega(1.0, 0.0, 0.0);
  tracker.update(gyro_sample(1.0, omega));
  tracker.update(gyro_sample(1.1, omega));
  EXPECT_EQ(tracker.update(gyro_sample(1.1, omega)).status, kStatusRejectedTime);
  EXPECT_EQ(tracker.update(gyro_sample(0.5, omega)).status, kStatusRejectedTime);
  const Estimate& e = tracker.update(gyro_sample(1.2, omega));
  EXPECT_EQ(e.status, 0u);
  EXPECT_LT(s3::rotation_angle(e.q, s3::exp_half<double>(omega * 0.2 / 2)), 1e-14);
  EXPECT_EQ(tracker.counters().rejected_time, 2u);
  EXPECT_EQ(tracker.counters().samples, 5u);
}

TEST(Tracker, DoesNotIntegrateAcrossAGapAndFlagsIt) {
  TrackerParams params;
  params.max_gap_s = 0.05;
  // 100 Hz with a 0.5 s dropout every 100 samples.
  const auto times = testing::jittered_times(1000, 0.01, 0.1, 100, 0.5, 11);
  const Vector3d omega(0.0, 0.4, 0.0);
  Tracker tracker(params);
  double integrated_time = 0.0;
  int flagged = 0;
  for (std::size_t k = 0; k < times.size(); ++k) {
    const Estimate& e = tracker.update(gyro_sample(times[k], omega));
    if (e.status & kStatusGap) {
      ++flagged;
    } else if (k > 0) {
      integrated_time += times[k] - times[k - 1];
    }
  }
  EXPECT_EQ(flagged, 9);
  EXPECT_EQ(tracker.counters().gaps, 9u);
  EXPECT_EQ(tracker.counters().integrated, times.size() - 1 - 9);
  EXPECT_LT(
      s3::rotation_angle(tracker.estimate().q, s3::exp_half<double>(omega * integrated_time / 2)),
      1e-12);
}

TEST(Tracker, ResumingAcceptsAClockThatRestartedAndKeepsTheOrientation) {
  Tracker tracker;
  const Vector3d omega(0.0, 0.0, 1.0);
  tracker.update(gyro_sample(100.0, omega));
  tracker.update(gyro_sample(100.5, omega));
  const Quaterniond before = tracker.estimate().q;
  tracker.resume();
  const Estimate& e = tracker.update(gyro_sample(0.0, omega));  // the device restarted at 0
  EXPECT_EQ(e.status, kStatusResumed);
  EXPECT_EQ(e.q.coeffs(), before.coeffs());
  const Estimate& next = tracker.update(gyro_sample(0.5, omega));
  EXPECT_EQ(next.status, 0u);
  EXPECT_LT(s3::rotation_angle(next.q, before * s3::exp_half<double>(omega * 0.25)), 1e-14);
  tracker.set_gyro_bias(omega);
  EXPECT_LT(tracker.update(gyro_sample(1.0, omega)).omega_rad_s.norm(), 1e-15);
}

TEST(Tracker, SecondOrderOptionReachesTheIntegrator) {
  const testing::ConingMotion motion{.half_cone_rad = 0.2, .cone_rate_rad_s = 2 * std::numbers::pi};
  const auto samples = testing::coning_samples(motion, 100.0, 5.0);
  double error[2];
  for (int order = 0; order < 2; ++order) {
    TrackerParams params;
    params.integrator = order == 0 ? IntegratorOrder::first : IntegratorOrder::second;
    params.initial_orientation = motion.orientation(0.0);
    Tracker tracker(params);
    for (const auto& s : samples) tracker.update(s);
    error[order] = s3::rotation_angle(tracker.estimate().q, motion.orientation(5.0));
  }
  EXPECT_LT(error[1] * 10, error[0]);
}

// A level sensor turning slowly about z at 100 Hz, with accelerometer and magnetometer.
ImuSample level_sample(std::size_t k) {
  ImuSample s;
  s.t_s = 0.01 * static_cast<double>(k);
  s.gyro_rad_s = Eigen::Vector3d(0, 0, 0.1);
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.1 * s.t_s, Eigen::Vector3d::UnitZ()));
  s.accel_m_s2 = Eigen::Vector3d(q.conjugate() * Eigen::Vector3d(0, 0, 9.81));
  s.mag_uT = Eigen::Vector3d(q.conjugate() * Eigen::Vector3d(0, 20, -40));
  return s;
}

TEST(Tracker, AReadingNoImuCanReportNeverReachesTheState) {
  // One huge but finite value (the ascii protocol has no checksum: one bad line is enough) used
  // to overflow |ω|² in the exp map and leave every later orientation NaN.
  for (const TrackingMode mode : {TrackingMode::gyro, TrackingMode::six_d, TrackingMode::nine_d}) {
    TrackerParams params;
    params.mode = mode;
    Tracker tracker(params), clean(params);
    for (std::size_t k = 0; k < 3000; ++k) {
      ImuSample s = level_sample(k);
      const Estimate expected = clean.update(s);
      if (k == 1000) s.gyro_rad_s.x() = 1e200;
      if (k == 1500) s.accel_m_s2->y() = -1e200;
      if (k == 2000) s.mag_uT->z() = 1e200;
      const Estimate& e = tracker.update(s);
      ASSERT_TRUE(e.q.coeffs().allFinite()) << "sample " << k;
      ASSERT_TRUE(e.bias_rad_s.allFinite()) << "sample " << k;
      if (k == 1000) {
        EXPECT_EQ(e.status, kStatusRejectedImplausible);
      }
      // The refused sample is integrated over by the next one; the others are simply unused.
      if (k > 1000) {
        EXPECT_LT(2 * s3::dist(e.q, expected.q), 1e-3) << "sample " << k;
      }
    }
    EXPECT_EQ(tracker.counters().rejected_implausible, 1u);
    EXPECT_EQ(tracker.counters().state_restorations, 0u);
  }
}

TEST(Tracker, TheOfflineSmootherIgnoresReadingsNoImuCanReport) {
  std::vector<ImuSample> samples;
  for (std::size_t k = 0; k < 3000; ++k) samples.push_back(level_sample(k));
  const std::vector<ImuSample> clean = samples;
  samples[1000].gyro_rad_s.x() = 1e200;
  samples[1500].accel_m_s2->y() = -1e200;
  samples[2000].mag_uT->z() = 1e200;
  TrackerParams params;
  params.mode = TrackingMode::nine_d;
  const SmoothedRun run = smooth_forward_backward(samples, params);
  const SmoothedRun reference = smooth_forward_backward(clean, params);
  EXPECT_EQ(run.estimates[1000].status, kStatusRejectedImplausible);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    ASSERT_TRUE(run.estimates[k].q.coeffs().allFinite()) << "sample " << k;
    if (k != 1000) {
      ASSERT_LT(2 * s3::dist(run.estimates[k].q, reference.estimates[k].q), 1e-3) << k;
    }
  }
}

TEST(Tracker, ABrokenStateIsRestoredAndFlagged) {
  // With no gap limit, an interval of 1e300 s overflows the step itself: the last resort.
  TrackerParams params;
  params.mode = TrackingMode::six_d;
  params.max_gap_s = std::numeric_limits<double>::infinity();
  Tracker tracker(params);
  for (std::size_t k = 0; k < 100; ++k) tracker.update(level_sample(k));
  const Estimate before = tracker.estimate();
  ImuSample far = level_sample(100);
  far.t_s = 1e300;
  const Estimate& e = tracker.update(far);
  EXPECT_TRUE(e.status & kStatusStateRestored);
  EXPECT_LT(s3::dist(e.q, before.q), 1e-15);
  EXPECT_EQ(e.bias_rad_s, before.bias_rad_s);
  EXPECT_EQ(tracker.counters().state_restorations, 1u);
  // Past that time nothing can be integrated; a resumed stream goes on from the restored state.
  tracker.resume();
  for (std::size_t k = 101; k < 200; ++k) {
    const Estimate& after = tracker.update(level_sample(k));
    ASSERT_FALSE(after.status & kStatusStateRestored) << "sample " << k;
    ASSERT_TRUE(after.q.coeffs().allFinite()) << "sample " << k;
  }
  EXPECT_EQ(tracker.counters().state_restorations, 1u);
}

TEST(Tracker, TheFastPathAndTheGeneralPathAgreeToTheBit) {
  // update() takes a fast path for a 6D or 9D stream without calibration matrices, and the
  // general path otherwise. A magnetometer matrix of 2·I changes no bit of what 9D computes (the
  // field's scale drops out, and doubling is exact), but sends every sample down the general
  // path: the two trackers must agree on every estimate, flag and counter. The stream turns about
  // a moving axis, rests, accelerates and has a gap, so that every part of the correction runs.
  TrackerParams fast_params, general_params;
  fast_params.mode = general_params.mode = TrackingMode::nine_d;
  general_params.mag_matrix = 2 * Eigen::Matrix3d::Identity();
  Tracker fast(fast_params), general(general_params);

  const Vector3d gyro_bias(0.004, -0.003, 0.002);  // rad/s, learned at rest
  Quaterniond truth = Quaterniond::Identity();
  double t = 0;
  std::uint32_t seen = 0;  // every flag any sample had
  for (std::size_t k = 0; k < 6000; ++k) {
    const bool resting = k > 2000 && k < 2600;
    const double dt = k == 4000 ? 1.0 : 0.01;  // s; one gap beyond max_gap_s
    t += dt;
    const Vector3d omega = resting
                               ? Vector3d::Zero()
                               : Vector3d(0.6 * std::sin(0.5 * t), 0.4 * std::cos(0.3 * t), 0.8);
    truth = s3::compose(truth, s3::exp_half<double>(omega * (dt / 2)));
    // A sustained lift between 30 and 35 s (m/s²).
    const Vector3d push = t > 30 && t < 35 ? Vector3d(0, 0, 4) : Vector3d::Zero();
    ImuSample s;
    s.t_s = t;
    s.gyro_rad_s = omega + gyro_bias;
    s.accel_m_s2 = truth.conjugate() * (Vector3d(0, 0, 9.81) + push);
    s.mag_uT = truth.conjugate() * Vector3d(0, 20, -40);
    const Estimate a = fast.update(s);
    const Estimate& b = general.update(s);
    ASSERT_EQ(a.q.coeffs(), b.q.coeffs()) << "sample " << k;
    ASSERT_EQ(a.status, b.status) << "sample " << k;
    ASSERT_EQ(a.bias_rad_s, b.bias_rad_s) << "sample " << k;
    ASSERT_EQ(a.omega_rad_s, b.omega_rad_s) << "sample " << k;
    ASSERT_EQ(a.t_s, b.t_s) << "sample " << k;
    ASSERT_EQ(a.sequence, b.sequence) << "sample " << k;
    ASSERT_EQ(a.bias_sigma_rad_s, b.bias_sigma_rad_s) << "sample " << k;
    ASSERT_EQ(a.inclination_error_deg, b.inclination_error_deg) << "sample " << k;
    ASSERT_EQ(a.heading_error_deg, b.heading_error_deg) << "sample " << k;
    seen |= a.status;
  }
  // The stream did what it was meant to: a rest, a rejected acceleration, a gap, a learned bias.
  EXPECT_TRUE(seen & kStatusAtRest);
  EXPECT_TRUE(seen & kStatusAccelRejected);
  EXPECT_TRUE(seen & kStatusGap);
  const TrackerCounters& c = fast.counters();
  EXPECT_EQ(c.gaps, 1u);
  EXPECT_EQ(c.integrated, general.counters().integrated);
  EXPECT_EQ(c.renormalizations, general.counters().renormalizations);
  EXPECT_LT((fast.estimate().bias_rad_s - gyro_bias).norm(), 0.2 * gyro_bias.norm());
}

}  // namespace
}  // namespace imutrack
