// 9D's heading: the Kalman filter that learns the gyro's scale error as the sensor turns, and the
// magnetometer's disturbance handling (a magnet carried along, readings that pass by chance inside
// a disturbance, the variance a rejection leaves). Synthetic streams on a turntable, with exact
// truth and ideal readings but for what each test puts in.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <vector>

#include "imutrack/logs/sample_log_reader.hpp"
#include "imutrack/replay/orientation_error.hpp"
#include "imutrack/tracker/s3.hpp"
#include "imutrack/tracker/tracker.hpp"

namespace imutrack {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr double kDeg = 180 / std::numbers::pi;
constexpr double kRateHz = 100;
const Vector3d kGravityWorld(0, 0, 9.81);
const Vector3d kFieldWorld(0, 20, -40);  // µT: y magnetic north, dip 63°

// A body tilted 20° about x on a table turning about the vertical at `rate_rad_s`: q(t) =
// Rz(rate t) ⊗ T, so the body rate T⁻¹ (0, 0, rate) is constant and the gyro step is exact.
struct Turntable {
  double rate_rad_s = 0.5;
  Quaterniond tilt = s3::exp_half<double>(Vector3d(20 / kDeg / 2, 0, 0));

  Quaterniond orientation(double t) const {
    return s3::compose(s3::exp_half<double>(Vector3d(0, 0, rate_rad_s * t / 2)), tilt);
  }
  Vector3d body_rate() const { return s3::rotate(tilt.conjugate(), Vector3d(0, 0, rate_rad_s)); }
};

struct TurntableRun {
  double worst_heading_deg = 0;  ///< after the first 10 s
  double final_heading_deg = 0;
  double rejected_s = 0;  ///< time flagged kStatusMagRejected
  bool reference_reset = false;
  double heading_scale_error = 0;  ///< learned, at the end
};

// Runs a 9D tracker over `seconds` on the turntable. field(t, q, body_field) may change the
// field reading; gyro_scale multiplies the gyro's reading (a scale error).
TurntableRun run_turntable(
    const Turntable& table, double seconds, const TrackerParams& params,
    const std::function<Vector3d(double, const Quaterniond&, const Vector3d&)>& field,
    double gyro_scale = 1.0) {
  Tracker tracker(params);
  TurntableRun run;
  const auto n = static_cast<std::size_t>(seconds * kRateHz);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) / kRateHz;
    const Quaterniond q = table.orientation(t);
    ImuSample x;
    x.t_s = t;
    x.gyro_rad_s = gyro_scale * table.body_rate();
    x.accel_m_s2 = s3::rotate(q.conjugate(), kGravityWorld);
    const Vector3d body_field = s3::rotate(q.conjugate(), kFieldWorld);
    x.mag_uT = field(t, q, body_field);
    const Estimate& e = tracker.update(x);
    if (e.status & kStatusMagRejected) run.rejected_s += 1 / kRateHz;
    run.reference_reset |= (e.status & kStatusMagReferenceReset) != 0;
    const double heading = std::abs(orientation_error(e.q, q).heading_rad) * kDeg;
    if (t > 10) run.worst_heading_deg = std::max(run.worst_heading_deg, heading);
    run.final_heading_deg = heading;
  }
  run.heading_scale_error = tracker.drift_correction().state().heading.scale_error;
  return run;
}

TrackerParams nine_d() {
  TrackerParams params;
  params.mode = TrackingMode::nine_d;
  params.initial_orientation = Turntable{}.orientation(0);
  params.drift.estimate_bias = false;  // the gyro is exact: nothing to learn
  return params;
}

TEST(HeadingFilter, AMagnetCarriedAlongNeverBecomesTheReference) {
  // From 20 s to 110 s a magnet rides on the sensor: a constant field in the body frame, which
  // turns with it. Its sum with the Earth's changes norm (10–50 µT) as the table turns, so it
  // never agrees with itself for mag_reject_max_s (60 s), though it lasts 90 s. (Before the
  // candidate had to agree with itself, the field after 60 s became the reference.)
  const auto magnet = [](double t, const Quaterniond&, const Vector3d& body_field) {
    return Vector3d(t >= 20 && t < 110 ? body_field + Vector3d(30, 0, 40) : body_field);
  };
  const TurntableRun run = run_turntable(Turntable{}, 140, nine_d(), magnet);
  EXPECT_FALSE(run.reference_reset);
  EXPECT_GT(run.rejected_s, 88.0);
  // The gyro is exact here, so holding the heading while the magnet rides is all it takes
  // (measured: 2e-6°).
  EXPECT_LT(run.worst_heading_deg, 0.01);
}

TEST(HeadingFilter, ReadingsThatPassInsideADisturbanceAreNotUsed) {
  // From 20 s to 50 s iron nearby turns the field by 30° in heading. For 1.1 s of every 2 s it
  // also changes the norm (×1.6, rejected); for the other 0.9 s the norm and dip are the
  // Earth's, and the readings pass the tests once their low-pass (τ 0.3 s) is back within 10%
  // (after 0.54 s). The field must agree for mag_undisturbed_min_s (1 s) before it is used
  // again, so those short runs never turn the heading.
  const Quaterniond turn = s3::exp_half<double>(Vector3d(0, 0, 30 / kDeg / 2));
  const auto iron = [&](double t, const Quaterniond& q, const Vector3d& body_field) {
    if (t < 20 || t >= 50) return body_field;
    const Vector3d turned = s3::rotate(q.conjugate(), s3::rotate(turn, kFieldWorld));
    return Vector3d(std::fmod(t - 20, 2.0) < 1.1 ? 1.6 * turned : turned);
  };
  const TurntableRun run = run_turntable(Turntable{}, 80, nine_d(), iron);
  EXPECT_GT(run.rejected_s, 30.0);
  // Measured: 0.10°, all of it at the onset, before the test's low-pass reaches the limit.
  EXPECT_LT(run.worst_heading_deg, 0.2);
  // Without the wait, the passing runs pull the heading towards the turned field (measured
  // 12.5°).
  TrackerParams no_wait = nine_d();
  no_wait.drift.mag_undisturbed_min_s = 0;
  EXPECT_GT(run_turntable(Turntable{}, 80, no_wait, iron).worst_heading_deg, 5.0);
}

TEST(HeadingFilter, TheHeadingVarianceGrowsWhileRejectedAndSettlesAfter) {
  TrackerParams params = nine_d();
  params.drift.gyro_scale_uncertainty = 0.005;
  Tracker tracker(params);
  const Turntable table;
  DriftCorrectionState settled, after_rejection;
  const std::size_t samples = static_cast<std::size_t>(150 * kRateHz);
  for (std::size_t k = 0; k < samples; ++k) {
    const double t = static_cast<double>(k) / kRateHz;
    const Quaterniond q = table.orientation(t);
    ImuSample x;
    x.t_s = t;
    x.gyro_rad_s = table.body_rate();
    x.accel_m_s2 = s3::rotate(q.conjugate(), kGravityWorld);
    const double scale = t >= 60 && t < 90 ? 2.0 : 1.0;  // a magnet nearby, 30 s
    x.mag_uT = scale * s3::rotate(q.conjugate(), kFieldWorld);
    tracker.update(x);
    const DriftCorrectionState& state = tracker.drift_correction().state();
    if (k + 1 == static_cast<std::size_t>(60 * kRateHz)) settled = state;
    if (k + 1 == static_cast<std::size_t>(90 * kRateHz)) after_rejection = state;
  }
  const DriftCorrectionState& end = tracker.drift_correction().state();
  ASSERT_EQ(tracker.counters().samples, samples);
  ASSERT_GT(settled.heading.variance_rad2, 0.0) << "the 60 s state was taken";
  // 30 s at 0.5 rad/s is Θ = 15 rad turned about the vertical with nothing measured: the
  // prediction F P Fᵀ + Q, summed, adds −2Θ c + Θ² σ_ŝ² (c the covariance) and the walk.
  const HeadingFilter heading(params.drift);
  const double turned = 15;
  EXPECT_NEAR(after_rejection.heading.variance_rad2 - settled.heading.variance_rad2,
              -2 * turned * settled.heading.scale_covariance +
                  turned * turned * settled.heading.scale_variance + heading.walk(30),
              0.02 * (after_rejection.heading.variance_rad2 - settled.heading.variance_rad2));
  EXPECT_GT(after_rejection.heading.variance_rad2, 2 * settled.heading.variance_rad2);
  // ... and the field, back, brings it down to where it had settled.
  // (a little below it: ŝ has been learned from more turns since)
  EXPECT_LT(end.heading.variance_rad2, 1.05 * settled.heading.variance_rad2);
  EXPECT_GT(end.heading.variance_rad2, 0.5 * settled.heading.variance_rad2);
}

// 300 s at 2 rad/s one way with a gyro reading 1% high: a heading drift of 0.02 rad/s, which a
// complementary filter answers with a lag of drift × τ_mag (0.4 rad at 20 s). Run with the
// default scale prior (learning) and with none (fixed).
struct ScaleErrorRuns {
  TurntableRun learning, fixed;
};
ScaleErrorRuns turn_with_a_scale_error(
    const std::function<Vector3d(double, const Quaterniond&, const Vector3d&)>& field) {
  Turntable table;
  table.rate_rad_s = 2.0;
  TrackerParams learning = nine_d();
  learning.initial_orientation = table.orientation(0);
  TrackerParams fixed = learning;
  fixed.drift.gyro_scale_uncertainty = 0;
  return {run_turntable(table, 300, learning, field, 1.01),
          run_turntable(table, 300, fixed, field, 1.01)};
}

TEST(HeadingFilter, ATurningSensorLearnsItsGyrosScaleError) {
  // The heading's second state learns the scale error from the field and turns it back at every
  // block.
  const ScaleErrorRuns runs =
      turn_with_a_scale_error([](double, const Quaterniond&, const Vector3d& f) { return f; });
  // 1% is twenty times the prior's σ (a good calibration's residual), so the learning takes
  // its time: measured 0.0095 after 300 s (600 rad turned), a heading 1.0° off against 22°.
  EXPECT_NEAR(runs.learning.heading_scale_error, 0.01, 0.001);
  EXPECT_EQ(runs.fixed.heading_scale_error, 0.0);
  EXPECT_GT(runs.fixed.final_heading_deg, 15.0);
  EXPECT_LT(runs.learning.final_heading_deg, 0.1 * runs.fixed.final_heading_deg);
}

TEST(HeadingFilter, ALearnedScaleErrorKeepsTheHeadingWhileTheFieldIsRejected) {
  // The same, and from 270 s to 300 s a magnet nearby doubles the field, which is rejected. The
  // gyro alone drifts by 0.02 rad/s × 30 s = 34° over it; with the learned scale error turned
  // back at every block the heading holds.
  const ScaleErrorRuns runs =
      turn_with_a_scale_error([](double t, const Quaterniond&, const Vector3d& f) {
        return Vector3d(t >= 270 && t < 300 ? 2.0 * f : f);
      });
  EXPECT_GT(runs.learning.rejected_s, 29.0);
  // Measured: 2.9° (what was not yet learned, 0.05%, over 60 rad, on the 1.0° of before) and
  // 57° (the lag of 22° and 34° of drift while rejected).
  EXPECT_GT(runs.fixed.final_heading_deg, 40.0);
  EXPECT_LT(runs.learning.final_heading_deg, 4.0);
}

TEST(HeadingFilter, AnUncalibratedMagnetometerTeachesNoScaleError) {
  // A hard-iron offset of 3 µT in the body frame (a magnetometer never calibrated): the field's
  // heading is off by up to 7° and back once per turn, and its norm moves by 7%, within the
  // tests. On a turntable turning one way with an exact gyro, that error is periodic in the
  // angle turned, not growing with it: the scale state must not take it for one.
  const Turntable table;
  const auto offset = [](double, const Quaterniond&, const Vector3d& f) {
    return Vector3d(f + Vector3d(3, 0, 0));
  };
  TrackerParams fixed = nine_d();
  fixed.drift.gyro_scale_uncertainty = 0;
  const TurntableRun without = run_turntable(table, 300, fixed, offset);
  const TurntableRun with = run_turntable(table, 300, nine_d(), offset);
  // Measured: 5e-5 learned (against a prior σ of 5e-4), and a worst heading error of 1.743°
  // against 1.736° (τ_mag averages the offset's error over each 12.6 s turn).
  EXPECT_LT(std::abs(with.heading_scale_error), 2e-4);
  EXPECT_GT(without.worst_heading_deg, 1.0);
  EXPECT_LT(with.worst_heading_deg, without.worst_heading_deg + 0.05);
}

// The scale error a real 9D stream teaches, with all defaults: the one it turns back by at the
// end of the log.
double learned_scale_error(const std::string& trial) {
  Tracker tracker{TrackerParams{}};
  double scale_error = 0;
  for (const ImuSample& x :
       read_sample_log(std::string(IMUTRACK_SOURCE_DIR) + "/recordings/broad/" + trial + ".csv.gz"))
    scale_error = tracker.update(x).gyro_scale_error;
  return scale_error;
}

TEST(HeadingFilter, FastTurnsOneWayTeachTheScaleErrorAndTurnsBackAndForthDoNot) {
  // BROAD 08 spins fast (400°/s) mostly one way: measured −0.0026, the gyro reading low.
  const double spun = learned_scale_error("08_undisturbed_fast_rotation_with_breaks_A");
  EXPECT_LT(spun, -0.0015);
  EXPECT_GT(spun, -0.004);
  // 07 turns as fast, by hand, back and forth: each turn undoes the last (measured 3e-5).
  EXPECT_LT(std::abs(learned_scale_error("07_undisturbed_fast_rotation_B")), 0.0003);
}

}  // namespace
}  // namespace imutrack
