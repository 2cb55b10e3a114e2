// Every BROAD trial in recordings/broad/ (nine, one or two of each kind of motion the benchmark
// has), replayed with the defaults in 6d, 9d and 9d offline and scored the benchmark's way. Each
// score has a bound set just above the value measured when the bound was written (docs/replay.md,
// "Accuracy on BROAD"), so that no change can bring back a runaway or lose accuracy on one kind
// of motion unnoticed; a change that improves a score lowers its bound.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "imutrack/replay/replay.hpp"

namespace imutrack {
namespace {

struct Score {
  double total, heading, inclination;  // RMS over the movement phase, degrees
};

struct Trial {
  const char* name;
  Score six_d, nine_d, offline;  // measured with the defaults
  Score vqf_nine_d;              // VQF 2.1.1 with its defaults (recordings/README.md)
};

// clang-format off
constexpr Trial kTrials[] = {
    {"02_undisturbed_slow_rotation_B",
     {0.980, 0.727, 0.657}, {1.294, 1.217, 0.441}, {0.781, 0.716, 0.312}, {1.38, 1.31, 0.43}},
    {"07_undisturbed_fast_rotation_B",
     {1.981, 1.700, 1.017}, {1.690, 1.333, 1.039}, {1.624, 1.311, 0.959}, {1.75, 1.43, 1.02}},
    {"08_undisturbed_fast_rotation_with_breaks_A",
     {19.095, 19.018, 1.721}, {3.662, 3.206, 1.770}, {2.063, 1.843, 0.927}, {3.34, 2.84, 1.76}},
    {"12_undisturbed_slow_translation_C",
     {2.880, 2.869, 0.254}, {1.428, 1.405, 0.256}, {0.788, 0.764, 0.193}, {1.36, 1.33, 0.25}},
    {"15_undisturbed_fast_translation_A",
     {2.628, 2.600, 0.386}, {1.917, 1.860, 0.466}, {2.439, 2.374, 0.561}, {2.31, 2.26, 0.47}},
    {"24_disturbed_tapping_A",
     {1.415, 1.280, 0.604}, {1.340, 1.197, 0.604}, {1.005, 0.864, 0.513}, {1.55, 1.42, 0.61}},
    {"26_disturbed_phone_vibration_A",
     {1.777, 1.686, 0.561}, {1.516, 1.408, 0.562}, {1.312, 1.207, 0.515}, {1.75, 1.66, 0.56}},
    {"28_disturbed_stationary_magnet_A",
     {6.178, 6.053, 1.238}, {2.148, 1.769, 1.218}, {1.578, 1.356, 0.806}, {4.04, 3.86, 1.21}},
    {"33_disturbed_attached_magnet_2cm",
     {5.013, 4.975, 0.615}, {1.664, 1.553, 0.597}, {1.402, 1.346, 0.393}, {3.75, 3.70, 0.60}},
};
// clang-format on

// Room for rounding differences between builds (the sanitizer build, another compiler), far
// below what any change of the filter moves a score by.
constexpr double kMargin = 0.02;  // degrees

Score replay(const std::string& trial, TrackingMode mode, bool offline) {
  const std::string base = std::string(IMUTRACK_SOURCE_DIR) + "/recordings/broad/" + trial;
  ReplayOptions o;
  o.log_path = base + ".csv.gz";
  o.truth_path = base + "_truth.csv.gz";
  o.segments_path = base + "_movement_segments.csv";
  o.tracker.mode = mode;
  o.offline = offline;
  const ReplayReport r = run_replay(o);
  return {r.score->rms.total_deg(), r.score->rms.heading_deg(), r.score->rms.inclination_deg()};
}

void expect_within(const Score& got, const Score& measured, const std::string& what) {
  EXPECT_LT(got.total, measured.total + kMargin) << what;
  EXPECT_LT(got.heading, measured.heading + kMargin) << what;
  EXPECT_LT(got.inclination, measured.inclination + kMargin) << what;
}

class BroadTrial : public ::testing::TestWithParam<Trial> {};

TEST_P(BroadTrial, ScoresStayWithinTheirBoundsInEveryMode) {
  const Trial& t = GetParam();
  const Score six = replay(t.name, TrackingMode::six_d, false);
  const Score nine = replay(t.name, TrackingMode::nine_d, false);
  const Score offline = replay(t.name, TrackingMode::nine_d, true);
  std::printf("%s: 6d %.3f/%.3f/%.3f, 9d %.3f/%.3f/%.3f, 9d offline %.3f/%.3f/%.3f\n", t.name,
              six.total, six.heading, six.inclination, nine.total, nine.heading, nine.inclination,
              offline.total, offline.heading, offline.inclination);
  expect_within(six, t.six_d, std::string(t.name) + " 6d");
  expect_within(nine, t.nine_d, std::string(t.name) + " 9d");
  expect_within(offline, t.offline, std::string(t.name) + " 9d offline");
  // No runaway: on every kind of motion the horizon holds to 2°.
  for (const Score& s : {six, nine, offline}) EXPECT_LT(s.inclination, 2.0) << t.name;
  // Neither the live 9D filter nor the smoother, which sees the whole log, is ever far behind
  // VQF's live filter (08, fast turns one way, was 1.5° behind before the heading filter learned
  // the gyro's scale error).
  EXPECT_LT(nine.total, t.vqf_nine_d.total + 0.5) << t.name;
  EXPECT_LT(offline.total, t.vqf_nine_d.total + 0.5) << t.name;
}

INSTANTIATE_TEST_SUITE_P(AllNine, BroadTrial, ::testing::ValuesIn(kTrials),
                         [](const ::testing::TestParamInfo<Trial>& p) {
                           return "trial_" + std::string(p.param.name).substr(0, 2);
                         });

}  // namespace
}  // namespace imutrack
