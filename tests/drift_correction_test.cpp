// The 6D and 9D drift correction: synthetic streams with known truth (constant bias, bias steps,
// sustained accelerations, magnetic disturbances), gyro mode unchanged bit for bit, and BROAD.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>

#include "imutrack/replay/orientation_error.hpp"
#include "imutrack/tracker/forward_backward_smoother.hpp"
#include "imutrack/tracker/s3.hpp"
#include "imutrack/tracker/tracker.hpp"
#include "support/synthetic_motion.hpp"

namespace imutrack {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr double kDeg = 180 / std::numbers::pi;
const Vector3d kGravityWorld(0, 0, 9.81);
const Vector3d kFieldWorld(0, 20, -40);  // µT: y magnetic north, dip 63°

// A stream with truth: coning motion for `seconds` after `rest_s` at its start pose, at `rate` Hz
// (100 unless told), with a gyro bias and the readings an ideal accelerometer and magnetometer
// would give. With `jitter`, each time is off its nominal one by up to that fraction of the
// interval, as a host clock stamping arrivals would make it.
struct Stream {
  std::vector<ImuSample> samples;
  std::vector<Quaterniond> truth;
};

Stream coning_stream(double rest_s, double seconds, const Vector3d& bias, double rate = 100,
                     double jitter = 0) {
  testing::ConingMotion motion{.half_cone_rad = 0.3, .cone_rate_rad_s = 1.0};
  Stream s;
  const auto n = static_cast<std::size_t>((rest_s + seconds) * rate);
  double previous_tm = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double nominal = static_cast<double>(k);
    const double t = (nominal + jitter * std::sin(1.7 * nominal)) / rate;
    const double tm = std::max(t - rest_s, 0.0);
    const Quaterniond q = motion.orientation(tm);
    ImuSample x;
    x.t_s = t;
    x.gyro_rad_s = bias + (tm > 0 ? motion.mean_body_rate(previous_tm, tm) : Vector3d::Zero());
    x.accel_m_s2 = Vector3d(q.conjugate() * kGravityWorld);
    x.mag_uT = Vector3d(q.conjugate() * kFieldWorld);
    s.samples.push_back(x);
    s.truth.push_back(q);
    previous_tm = tm;
  }
  return s;
}

TEST(DriftCorrection, GyroModeIsBitIdenticalToTheIntegratorAlone) {
  const Stream s = coning_stream(2, 20, Vector3d(0.01, -0.02, 0.005));
  TrackerParams params;
  params.mode = TrackingMode::gyro;
  params.initial_orientation = Quaterniond::Identity();
  Tracker tracker(params);
  GyroIntegrator integrator(IntegratorOrder::first, Quaterniond::Identity());
  for (std::size_t k = 0; k < s.samples.size(); ++k) {
    const Estimate& e = tracker.update(s.samples[k]);
    if (k > 0) integrator.step(s.samples[k].gyro_rad_s, s.samples[k].t_s - s.samples[k - 1].t_s);
    ASSERT_EQ(e.q.coeffs(), integrator.orientation().coeffs()) << "sample " << k;
    ASSERT_EQ(e.bias_rad_s, Vector3d::Zero());
  }
}

TEST(DriftCorrection, AutomaticModeIsTheRichestTheSamplesAllow) {
  ImuSample g;
  Tracker gyro_only;
  gyro_only.update(g);
  EXPECT_EQ(gyro_only.mode(), TrackingMode::gyro);
  g.accel_m_s2 = kGravityWorld;
  Tracker six;
  six.update(g);
  EXPECT_EQ(six.mode(), TrackingMode::six_d);
  g.mag_uT = kFieldWorld;
  Tracker nine;
  nine.update(g);
  EXPECT_EQ(nine.mode(), TrackingMode::nine_d);
}

TEST(DriftCorrection, SixDHoldsInclinationAndLearnsAConstantBiasAtRest) {
  const Vector3d bias(0.01, -0.02, 0.015);  // rad/s: 0.6-1.1 °/s, far worse than a calibrated gyro
  const Stream s = coning_stream(10, 120, bias);
  TrackerParams params;
  params.mode = TrackingMode::six_d;
  Tracker tracker(params);
  double worst_inclination = 0;
  bool flagged_rest = false;
  for (std::size_t k = 0; k < s.samples.size(); ++k) {
    const Estimate& e = tracker.update(s.samples[k]);
    flagged_rest |= (e.status & kStatusAtRest) != 0;
    if (k == 999) {  // end of the rest: bias learned to 1% and its uncertainty says so
      EXPECT_LT((e.bias_rad_s - bias).norm(), 0.01 * bias.norm());
      EXPECT_LT(e.bias_sigma_rad_s, 1e-3);
    }
    if (s.samples[k].t_s > 15) {
      worst_inclination =
          std::max(worst_inclination, orientation_error(e.q, s.truth[k]).inclination_rad * kDeg);
    }
  }
  EXPECT_TRUE(flagged_rest);
  EXPECT_LT(worst_inclination, 0.5);
}

TEST(DriftCorrection, WithoutARestTheInclinationStillConvergesAndTheBiasIsLearnedWhileMoving) {
  // No rest at all, a bias of 1 °/s on every axis: 6D corrects the tilt it causes, and the
  // integral term (here τ_b = 100 s) learns the part of the bias the tilt sees.
  const Vector3d bias(0.0175, 0.0175, 0.0175);
  const Stream s = coning_stream(0, 600, bias);
  TrackerParams params;
  params.mode = TrackingMode::six_d;
  params.drift.tau_motion_bias_s = 100;
  Tracker tracker(params);
  double worst_inclination = 0;
  for (std::size_t k = 0; k < s.samples.size(); ++k) {
    const Estimate& e = tracker.update(s.samples[k]);
    if (s.samples[k].t_s > 300) {
      worst_inclination =
          std::max(worst_inclination, orientation_error(e.q, s.truth[k]).inclination_rad * kDeg);
    }
  }
  // Before the bias is learned the tilt lags by bias × τ_a (0.0247 rad/s × 3 s = 4.2°).
  EXPECT_LT(worst_inclination, 1.0);
  // The axes the tilt sees are learned to 2%; the vertical one is not observable in 6D.
  const Vector3d learned = tracker.gyro_bias_rad_s();
  EXPECT_NEAR(learned.x(), bias.x(), 0.02 * bias.x()) << learned.transpose();
  EXPECT_NEAR(learned.y(), bias.y(), 0.02 * bias.y()) << learned.transpose();
}

TEST(DriftCorrection, ABiasStepIsRelearnedAtTheNextRest) {
  Stream a = coning_stream(10, 30, Vector3d(0.01, 0, 0));
  const Stream b = coning_stream(10, 0, Vector3d(0.02, -0.01, 0.005));
  for (auto x : b.samples) {
    x.t_s += a.samples.back().t_s + 0.01;
    x.accel_m_s2 = a.samples.back().accel_m_s2;  // resting where the motion ended
    x.mag_uT = a.samples.back().mag_uT;
    a.samples.push_back(x);
  }
  TrackerParams params;
  params.mode = TrackingMode::nine_d;
  Tracker tracker(params);
  for (const auto& x : a.samples) tracker.update(x);
  EXPECT_LT((tracker.gyro_bias_rad_s() - Vector3d(0.02, -0.01, 0.005)).norm(), 2e-4);
}

// A stream of any motion: the orientation and the world-frame acceleration as functions of time,
// sampled at 100 Hz. Each sample's rate is the one that, held over its interval, turns the previous
// orientation into this one (2 log(q_{k−1}⁻¹ q_k) / Δt, eqs. 2.7-2.8); the accelerometer reads the
// specific force q⁻¹ (g + a), in the body frame (g up: the reading at rest).
template <typename Orientation, typename Acceleration>
Stream motion_stream(double seconds, Orientation orientation, Acceleration accel_world) {
  Stream s;
  constexpr double kRate = 100;
  const auto n = static_cast<std::size_t>(seconds * kRate);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) / kRate;
    const Quaterniond q = orientation(t);
    ImuSample x;
    x.t_s = t;
    if (k > 0) x.gyro_rad_s = 2 * s3::log_half(s3::compose(s.truth.back().conjugate(), q)) * kRate;
    x.accel_m_s2 = Vector3d(q.conjugate() * (kGravityWorld + accel_world(t)));
    x.mag_uT = Vector3d(q.conjugate() * kFieldWorld);
    s.samples.push_back(x);
    s.truth.push_back(q);
  }
  return s;
}

// Adds a world-frame acceleration (m/s²) to the accelerometer's readings in [from_s, to_s).
void add_acceleration(Stream& s, double from_s, double to_s, const Vector3d& accel_world) {
  for (std::size_t k = 0; k < s.samples.size(); ++k) {
    const double t = s.samples[k].t_s;
    if (t >= from_s && t < to_s) *s.samples[k].accel_m_s2 += s.truth[k].conjugate() * accel_world;
  }
}

// What the tracker did over a stream: its inclination error against the truth in a time window,
// and how long the accelerometer was rejected.
struct AccelerationRun {
  double worst_inclination_deg = 0;  ///< in [from_s, to_s)
  double worst_reported_deg = 0;     ///< inclination_error_deg in [from_s, to_s)
  double rejected_s = 0;             ///< in all
  double longest_rejection_s = 0;
  double final_inclination_deg = 0;
};

AccelerationRun run_6d(const Stream& s, double from_s, double to_s) {
  TrackerParams params;
  params.mode = TrackingMode::six_d;
  Tracker tracker(params);
  AccelerationRun r;
  double run_s = 0;
  for (std::size_t k = 0; k < s.samples.size(); ++k) {
    const Estimate& e = tracker.update(s.samples[k]);
    const double t = s.samples[k].t_s;
    const bool rejected = (e.status & kStatusAccelRejected) != 0;
    r.rejected_s += rejected ? 0.01 : 0;
    run_s = rejected ? run_s + 0.01 : 0;
    r.longest_rejection_s = std::max(r.longest_rejection_s, run_s);
    const double inclination = orientation_error(e.q, s.truth[k]).inclination_rad * kDeg;
    if (t >= from_s && t < to_s) {
      r.worst_inclination_deg = std::max(r.worst_inclination_deg, inclination);
      r.worst_reported_deg = std::max(r.worst_reported_deg, e.inclination_error_deg);
    }
    r.final_inclination_deg = inclination;
  }
  return r;
}

// A car on a level road: heading ψ(t), no pitch or roll.
Quaterniond yawed(double psi) {
  return Quaterniond(Eigen::AngleAxisd(psi, Vector3d::UnitZ()));
}

TEST(SustainedAcceleration, AnEstimateErrorIsNotMistakenForAnAcceleration) {
  // The estimate starts 15° tilted while the sensor turns, with no acceleration at all. A test of
  // the force's direction against the estimated up would reject the readings that would correct
  // it (that ran the error away to 17° on BROAD's translation trials).
  const Stream s = coning_stream(0, 60, Vector3d::Zero());
  TrackerParams params;
  params.mode = TrackingMode::six_d;
  params.initial_orientation =
      Quaterniond(Eigen::AngleAxisd(15 / kDeg, Vector3d::UnitX())) * s.truth.front();
  Tracker tracker(params);
  double rejected_s = 0, worst_after_15_s = 0;
  for (std::size_t k = 0; k < s.samples.size(); ++k) {
    const Estimate& e = tracker.update(s.samples[k]);
    if (e.status & kStatusAccelRejected) rejected_s += 0.01;
    if (s.samples[k].t_s >= 15) {
      worst_after_15_s =
          std::max(worst_after_15_s, orientation_error(e.q, s.truth[k]).inclination_rad * kDeg);
    }
  }
  EXPECT_EQ(rejected_s, 0);
  EXPECT_LT(worst_after_15_s, 0.5);  // 15° · e^(−15 s / 3 s) = 0.1°
}

TEST(SustainedAcceleration, AVehicleAcceleratingFor20sTiltsTheEstimateNoFurtherThanTheForce) {
  // 4 m/s² along world x from 20 to 40 s while the sensor turns: the force leans by
  // atan(4 / 9.81) = 22.2° from the vertical. Its norm changes by 0.78 m/s² only, so nothing can
  // tell it from a tilt but its duration: the low-pass takes it in with τ = 3 s, and gives it back.
  Stream s = coning_stream(5, 75, Vector3d::Zero());
  add_acceleration(s, 20, 40, Vector3d(4, 0, 0));
  const AccelerationRun r = run_6d(s, 20.1, 40);
  EXPECT_LT(r.rejected_s, 0.5);
  EXPECT_LT(r.worst_inclination_deg, 22.2 * 1.05);  // a Butterworth step overshoots by 4.3%
  EXPECT_GT(r.worst_reported_deg, 22.2 - 1.0);      // the accelerometer's lean, as it starts
  // 40 s after it ends (13 τ) the estimate is back at the accelerometer's level.
  EXPECT_LT(r.final_inclination_deg, 0.1);
}

TEST(SustainedAcceleration, ALiftIsRejectedForABoundedTimeAndDoesNotTilt) {
  // 3 m/s² upwards for 15 s: the force stays vertical, its norm is 12.8 m/s² (more than
  // accel_reject_m_s2 = 2 from g once the low-pass has seen it).
  Stream s = coning_stream(5, 45, Vector3d::Zero());
  add_acceleration(s, 20, 35, Vector3d(0, 0, 3));
  const AccelerationRun r = run_6d(s, 15, 50);
  EXPECT_GT(r.rejected_s, 8.0);
  EXPECT_LE(r.longest_rejection_s, DriftCorrectionParams{}.accel_reject_max_s + 0.02);
  EXPECT_LT(r.worst_inclination_deg, 0.2);
}

TEST(SustainedAcceleration, ACentripetalAccelerationInALongTurnIsBounded) {
  // A car at 10 m/s turns at 0.2 rad/s for 30 s (a full circle and more): 2 m/s² towards the
  // centre, turning with the car, atan(2 / 9.81) = 11.5° of lean; then 30 s straight on.
  constexpr double kTurnRate = 0.2, kSpeed = 10, kStart = 10, kEnd = 40;
  const auto heading = [&](double t) {
    return kTurnRate * std::clamp(t - kStart, 0.0, kEnd - kStart);
  };
  const Stream s = motion_stream(
      70, [&](double t) { return yawed(heading(t)); },
      [&](double t) {
        if (t < kStart || t >= kEnd) return Vector3d(0, 0, 0);
        // Left of the direction of travel (cos ψ, sin ψ, 0): (−sin ψ, cos ψ, 0).
        return Vector3d(Vector3d(-std::sin(heading(t)), std::cos(heading(t)), 0) * kSpeed *
                        kTurnRate);
      });
  const AccelerationRun r = run_6d(s, kStart, kEnd);
  EXPECT_EQ(r.rejected_s, 0);
  EXPECT_LT(r.worst_inclination_deg, 11.5 + 0.5);
  EXPECT_LT(r.final_inclination_deg, 0.2);  // 30 s = 10 τ after the turn
}

TEST(SustainedAcceleration, AVehicleBrakingFor3sIsHalfFilteredOutAndForgotten) {
  // −6 m/s² for 3 s (65 km/h to rest): 31° of lean. A 3 s pulse reaches two thirds through a
  // second-order low-pass of τ = 3 s; 20 s later it has gone.
  const Stream s = motion_stream(
      50, [](double) { return yawed(0.3); },
      [](double t) {
        return t >= 20 && t < 23 ? Vector3d(-6 * std::cos(0.3), -6 * std::sin(0.3), 0)
                                 : Vector3d(0, 0, 0);
      });
  const AccelerationRun r = run_6d(s, 20, 30);
  EXPECT_EQ(r.rejected_s, 0);
  EXPECT_LT(r.worst_inclination_deg, 0.7 * 31.5);
  EXPECT_GT(r.worst_inclination_deg, 0.3 * 31.5);  // it is the low-pass that bounds it
  EXPECT_LT(r.final_inclination_deg, 0.2);
}

TEST(DriftCorrection, TheSlowStartOfATurnIsNotLearnedAsABiasStep) {
  // 10 s at rest, then a turn about a horizontal axis that starts slowly: 5 s at 0.2 °/s, below
  // every rest threshold, then 5 °/s. Only the accelerometer can tell the slow part from a bias
  // that has stepped (BROAD 12 starts this way). Gyro noise as BROAD's, 1.5 mrad/s per sample.
  constexpr double kSlow = 0.0035, kFast = 0.087;  // rad/s
  const auto angle = [](double t) {
    return kSlow * std::clamp(t - 10, 0.0, 5.0) + kFast * std::max(t - 15, 0.0);
  };
  Stream s = motion_stream(
      30, [&](double t) { return Quaterniond(Eigen::AngleAxisd(angle(t), Vector3d::UnitX())); },
      [](double) { return Vector3d(0, 0, 0); });
  std::mt19937 random(7);
  std::normal_distribution<double> noise(0, 0.0015);
  for (auto& x : s.samples) x.gyro_rad_s += Vector3d(noise(random), noise(random), noise(random));
  TrackerParams params;
  params.mode = TrackingMode::six_d;
  Tracker tracker(params);
  double worst_bias = 0;
  for (const auto& x : s.samples) {
    tracker.update(x);
    if (x.t_s > 10) worst_bias = std::max(worst_bias, std::abs(tracker.gyro_bias_rad_s().x()));
  }
  // Measured: half the slow rate, the Kalman filter's ordinary gain over 5 s (the whole rate, in
  // a second, without the accelerometer's check).
  EXPECT_LT(worst_bias, 0.6 * kSlow);
}

TEST(DriftCorrection, NineDHoldsHeadingToTheFieldAndIgnoresAMagneticDisturbance) {
  Stream s = coning_stream(5, 200, Vector3d(0, 0, 0.005));  // a z bias: heading drift in 6D
  // A magnet nearby from 60 to 90 s: the field doubles and turns.
  for (std::size_t k = 0; k < s.samples.size(); ++k) {
    const double t = s.samples[k].t_s;
    if (t >= 60 && t < 90) *s.samples[k].mag_uT += s.truth[k].conjugate() * Vector3d(40, 0, 0);
  }
  TrackerParams params;
  params.mode = TrackingMode::nine_d;
  params.drift.tau_motion_bias_s = 100;  // so the z bias is learned from the field in time
  Tracker tracker(params);
  double worst_heading = 0, rejected_s = 0;
  for (std::size_t k = 0; k < s.samples.size(); ++k) {
    const Estimate& e = tracker.update(s.samples[k]);
    if (e.status & kStatusMagRejected) rejected_s += 0.01;
    if (s.samples[k].t_s > 30) {
      worst_heading =
          std::max(worst_heading, orientation_error(e.q, s.truth[k]).heading_rad * kDeg);
    }
  }
  // The 30 s, and after them the 1 s the field must agree again before it is used
  // (mag_undisturbed_min_s) and the test's low-pass (τ 0.3 s) coming back within 10% of the norm.
  EXPECT_NEAR(rejected_s, 31.5, 0.5);
  // Without the field, 0.005 rad/s drift for 30 s would be 8.6° (less the bias learned before);
  // the gyro alone is all there is during the disturbance, and the field brings heading back.
  EXPECT_LT(worst_heading, 9.0);
  EXPECT_LT(orientation_error(tracker.estimate().q, s.truth.back()).heading_rad * kDeg, 0.5);
}

TEST(DriftCorrection, ALastingNewFieldBecomesTheReference) {
  Stream s = coning_stream(5, 120, Vector3d::Zero());
  for (std::size_t k = 0; k < s.samples.size(); ++k) {
    if (s.samples[k].t_s >= 20) *s.samples[k].mag_uT *= 1.5;  // moved next to steel for good
  }
  TrackerParams params;
  params.mode = TrackingMode::nine_d;
  Tracker tracker(params);
  bool reset = false;
  double rejected_after_reset_s = 0;
  for (const auto& x : s.samples) {
    const Estimate& e = tracker.update(x);
    if (reset && (e.status & kStatusMagRejected)) rejected_after_reset_s += 0.01;
    reset |= (e.status & kStatusMagReferenceReset) != 0;
  }
  EXPECT_TRUE(reset);
  EXPECT_EQ(rejected_after_reset_s, 0);
  EXPECT_NEAR(tracker.drift_correction().state().mag_reference.norm, 1.5 * kFieldWorld.norm(),
              0.01 * kFieldWorld.norm());
}

// The correction runs once per correction_period_s on what the samples since gathered. That must
// give the estimate a correction at every sample gives, at any sensor rate and with a jittery
// clock (periods of varying length). Between corrections the gyro's remaining bias drifts for one
// period more (here up to 0.02 rad/s × 40 ms = 0.05°).
// (What the period saves, the cost per sample, is measured by bench/tracker_modes_bench, not here.)
TEST(DriftCorrection, TheCorrectionPeriodDoesNotChangeTheEstimate) {
  const struct { double rate_hz, jitter; } streams[] = {{100, 0}, {1000, 0}, {100, 0.3}};
  for (const auto& [rate, jitter] : streams) {
    const Stream s = coning_stream(5, 60, Vector3d(0.01, -0.02, 0.005), rate, jitter);
    for (const TrackingMode mode : {TrackingMode::six_d, TrackingMode::nine_d}) {
      TrackerParams every_sample;
      every_sample.mode = mode;
      every_sample.drift.correction_period_s = 0;
      TrackerParams periodic = every_sample;
      periodic.drift.correction_period_s = DriftCorrectionParams{}.correction_period_s;
      Tracker a(every_sample), b(periodic);
      double worst_apart = 0, worst_a = 0, worst_b = 0;
      for (std::size_t k = 0; k < s.samples.size(); ++k) {
        const Estimate& ea = a.update(s.samples[k]);
        const Estimate& eb = b.update(s.samples[k]);
        // Converged, and the bias learned at rest. Until the heading filter settles (it starts
        // by averaging the field), its gain is high, and in the first 1.5 s the unknown 1.3°/s
        // bias tilts the estimate, which the field's heading shows: 9D's error is 0.9° at 10 s.
        if (s.samples[k].t_s < 20) continue;
        worst_apart = std::max(worst_apart, 2 * s3::dist(ea.q, eb.q) * kDeg);
        worst_a = std::max(worst_a, orientation_error(ea.q, s.truth[k]).total_rad * kDeg);
        worst_b = std::max(worst_b, orientation_error(eb.q, s.truth[k]).total_rad * kDeg);
      }
      char name[64];
      std::snprintf(name, sizeof name, "%.0f Hz, jitter %.1f, %s", rate, jitter,
                    mode == TrackingMode::six_d ? "6d" : "9d");
      // Measured (6d and 9d, 40 ms): 0.001 and 0.002 at 100 Hz, 0.002 and 0.010 at 1 kHz,
      // 0.001 and 0.007 with jitter; the error 0.08–0.11° in 6d, 0.36–0.41° in 9d.
      EXPECT_LT(worst_apart, 0.04) << name;
      EXPECT_LT(worst_b, worst_a + 0.02) << name;
      EXPECT_LT(worst_b, 0.5) << name;
      EXPECT_LT((a.gyro_bias_rad_s() - b.gyro_bias_rad_s()).norm(), 1e-4) << name;
    }
  }
}

TEST(DriftCorrection, AGapForgetsTheReadingsGatheredBeforeIt) {
  Stream s = coning_stream(2, 3, Vector3d::Zero());
  for (std::size_t k = 150; k < s.samples.size(); ++k) s.samples[k].t_s += 1;  // 1 s dropout
  TrackerParams params;
  params.mode = TrackingMode::nine_d;
  params.drift.correction_period_s = 0.045;  // closed by every fifth sample
  Tracker tracker(params);
  for (std::size_t k = 0; k < s.samples.size(); ++k) {
    const Estimate& e = tracker.update(s.samples[k]);
    const unsigned gathered = tracker.drift_correction().state().block.samples;
    if (k == 150) {
      ASSERT_TRUE(e.status & kStatusGap);
      EXPECT_EQ(gathered, 0u);
    }
    if (k == 151) {
      EXPECT_EQ(gathered, 1u);
    }
    EXPECT_LT(gathered, 5u) << "sample " << k;  // the fifth closes the block
  }
}

// The two passes' biases are fused by their variances: where one pass has just learned the bias
// at a rest and the other has carried its own through half a minute of motion, the fused bias is
// the first's. A rest with bias b1, 30 s of motion, and a rest after the bias stepped to b2: just
// after the first rest the forward pass knows b1 best, just before the last the backward pass
// knows b2 best. Fixed weights would put both halfway.
TEST(ForwardBackwardSmoother, FusesThePassesBiasesByTheirVariances) {
  const Vector3d b1(0.01, 0, 0), b2(0.02, -0.01, 0.005);
  Stream a = coning_stream(10, 30, b1);
  const Stream b = coning_stream(10, 0, b2);
  for (auto x : b.samples) {
    x.t_s += a.samples.back().t_s + 0.01;
    x.accel_m_s2 = a.samples.back().accel_m_s2;  // resting where the motion ended
    a.samples.push_back(x);
  }
  TrackerParams params;
  params.mode = TrackingMode::six_d;
  const SmoothedRun run = smooth_forward_backward(a.samples, params);
  const auto bias_at = [&](double t_s) {
    for (const Estimate& e : run.estimates) {
      if (e.t_s >= t_s) return e.bias_rad_s;
    }
    return Vector3d(Vector3d::Constant(NAN));
  };
  const double step = (b2 - b1).norm();
  EXPECT_LT((bias_at(11.0) - b1).norm(), 0.25 * step) << bias_at(11.0).transpose();
  EXPECT_LT((bias_at(39.0) - b2).norm(), 0.25 * step) << bias_at(39.0).transpose();
}

TEST(ForwardBackwardSmoother, NeedsNoConvergenceTimeAtTheStart) {
  // The first accelerometer reading is 20° off, so the causal filter starts tilted and needs
  // seconds to converge; the backward pass has converged by then.
  Stream s = coning_stream(0, 30, Vector3d::Zero());
  *s.samples[0].accel_m_s2 = Eigen::AngleAxisd(0.35, Vector3d::UnitX()) * *s.samples[0].accel_m_s2;
  TrackerParams params;
  params.mode = TrackingMode::six_d;
  Tracker causal(params);
  const SmoothedRun smoothed = smooth_forward_backward(s.samples, params);
  double causal_worst = 0, smoothed_worst = 0;
  for (std::size_t k = 0; k < s.samples.size(); ++k) {
    const Estimate& e = causal.update(s.samples[k]);
    causal_worst =
        std::max(causal_worst, orientation_error(e.q, s.truth[k]).inclination_rad * kDeg);
    smoothed_worst =
        std::max(smoothed_worst,
                 orientation_error(smoothed.estimates[k].q, s.truth[k]).inclination_rad * kDeg);
  }
  EXPECT_GT(causal_worst, 15.0);
  EXPECT_LT(smoothed_worst, 0.6 * causal_worst);
}

}  // namespace
}  // namespace imutrack
