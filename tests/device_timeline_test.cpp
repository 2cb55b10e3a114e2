// DeviceTimeline: a device clock that jumps, restarts or reports nonsense still gives one
// continuous, increasing timeline, with each jump counted.
#include "imutrack/drivers/timing/device_timeline.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace imutrack {
namespace {

using Placement = DeviceTimeline::Placement;

constexpr double kPeriod_s = 0.01;

// Feeds device times with arrivals a period apart (the host sees the samples come at 100 Hz);
// returns what was placed.
std::vector<DeviceTimeline::Placed> place_all(DeviceTimeline& timeline,
                                              const std::vector<double>& device_t_s) {
  std::vector<DeviceTimeline::Placed> out;
  for (std::size_t k = 0; k < device_t_s.size(); ++k) {
    out.push_back(timeline.place(device_t_s[k], 1000.0 + static_cast<double>(k) * kPeriod_s));
  }
  return out;
}

// Device times at 100 Hz from t0, with `jump` replacing sample `at` and every later one shifted
// by `shift_after` s.
std::vector<double> stream(std::size_t n, std::size_t at, double jump, double shift_after) {
  std::vector<double> t;
  for (std::size_t k = 0; k < n; ++k) {
    const double regular = 5.0 + static_cast<double>(k) * kPeriod_s;
    t.push_back(k == at ? jump : k > at ? regular + shift_after : regular);
  }
  return t;
}

void expect_regular_after_start(const std::vector<DeviceTimeline::Placed>& placed) {
  for (std::size_t k = 1; k < placed.size(); ++k) {
    ASSERT_NEAR(placed[k].t_s - placed[k - 1].t_s, kPeriod_s, 1e-9) << "sample " << k;
  }
}

TEST(DeviceTimeline, AContinuousClockPassesUnchanged) {
  DeviceTimeline timeline;
  const auto t = stream(500, 1000, 0, 0);
  const auto placed = place_all(timeline, t);
  for (std::size_t k = 0; k < t.size(); ++k) {
    EXPECT_EQ(placed[k].t_s, t[k]);
    EXPECT_EQ(placed[k].placement, Placement::continuous);
  }
  EXPECT_EQ(timeline.discontinuities(), 0u);
  EXPECT_NEAR(timeline.period_s(), kPeriod_s, 1e-12);
}

TEST(DeviceTimeline, AOneSampleGlitchForwardCostsTwoRebasedSamplesAndNoTime) {
  DeviceTimeline timeline;
  const auto placed = place_all(timeline, stream(300, 100, 1000009.0, 0));
  expect_regular_after_start(placed);
  EXPECT_EQ(placed[100].placement, Placement::rebased);
  EXPECT_EQ(placed[101].placement, Placement::rebased);  // back from the glitch
  EXPECT_EQ(placed[102].placement, Placement::continuous);
  EXPECT_EQ(timeline.discontinuities(), 2u);
}

TEST(DeviceTimeline, AClockRestartingAtZeroOrJumpingForGoodIsRebasedOnce) {
  for (const double after : {-5.0 - 1.0, 1e6, -4294967.296}) {  // back to 0, forward, a wrap
    DeviceTimeline timeline;
    const auto t = stream(300, 150, 5.0 + 150 * kPeriod_s + after, after);
    const auto placed = place_all(timeline, t);
    expect_regular_after_start(placed);
    EXPECT_EQ(placed[150].placement, Placement::rebased) << after;
    EXPECT_EQ(timeline.discontinuities(), 1u) << after;
    EXPECT_NEAR(timeline.last_discontinuity_s(), after + kPeriod_s, 1e-6) << after;
  }
}

TEST(DeviceTimeline, NonFiniteAndHugeTimesAreStepsOfOnePeriod) {
  for (const double bad : {std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::quiet_NaN(), 1e200, -1e200}) {
    DeviceTimeline timeline;
    const auto placed = place_all(timeline, stream(200, 80, bad, 0));
    expect_regular_after_start(placed);
    EXPECT_EQ(placed[80].placement, Placement::rebased) << bad;
  }
  // A clock stuck at 1e200 for good: every other sample is left out, the others keep their slots.
  DeviceTimeline stuck;
  std::vector<double> t = stream(100, 1000, 0, 0);
  for (std::size_t k = 50; k < t.size(); ++k) t[k] = 1e200 + static_cast<double>(k);
  const auto placed = place_all(stuck, t);
  std::size_t kept = 0;
  for (std::size_t k = 0; k < placed.size(); ++k) {
    if (placed[k].placement == Placement::dropped) continue;
    ++kept;
    EXPECT_NEAR(placed[k].t_s, 5.0 + static_cast<double>(k) * kPeriod_s, 1e-9) << k;
  }
  EXPECT_GE(kept, 75u);
}

TEST(DeviceTimeline, AMessageOutOfOrderIsLeftOutAndTheClockKept) {
  DeviceTimeline timeline;
  const std::vector<double> t = {1.00, 1.01, 1.03, 1.02, 1.04, 1.05};
  const auto placed = place_all(timeline, t);
  EXPECT_EQ(placed[3].placement, Placement::dropped);
  EXPECT_EQ(placed[4].placement, Placement::continuous);
  EXPECT_EQ(placed[4].t_s, 1.04);
  EXPECT_EQ(placed[5].t_s, 1.05);
  EXPECT_EQ(timeline.dropped(), 1u);
  EXPECT_EQ(timeline.discontinuities(), 0u);
}

TEST(DeviceTimeline, AClockResetSoonAfterItStartedCostsOneSample) {
  DeviceTimeline timeline;
  std::vector<double> t;
  for (int k = 0; k < 50; ++k) t.push_back(k * kPeriod_s);  // 0 … 0.49 s
  for (int k = 0; k < 50; ++k) t.push_back(k * kPeriod_s);  // reset to 0 again
  const auto placed = place_all(timeline, t);
  EXPECT_EQ(placed[50].placement, Placement::dropped);
  EXPECT_EQ(placed[51].placement, Placement::rebased);
  EXPECT_NEAR(placed[51].t_s, 0.51, 1e-9);  // in its own slot, the dropped one's before it
  EXPECT_NEAR(placed[99].t_s, 0.99, 1e-9);
  EXPECT_EQ(timeline.discontinuities(), 1u);
}

TEST(DeviceTimeline, ARealGapPassesAsTheDeviceDatesIt) {
  DeviceTimeline timeline;
  std::vector<DeviceTimeline::Placed> placed;
  placed.push_back(timeline.place(1.00, 50.00));
  placed.push_back(timeline.place(1.01, 50.01));
  placed.push_back(timeline.place(4.01, 53.02));  // 3 s of samples lost on the line
  // A host too busy to read for 0.8 s: the backlog arrives at once, one period apart on the device.
  placed.push_back(timeline.place(4.02, 53.90));
  placed.push_back(timeline.place(4.03, 53.90));
  for (const auto& p : placed) EXPECT_EQ(p.placement, Placement::continuous);
  EXPECT_EQ(placed[2].t_s, 4.01);
  EXPECT_EQ(timeline.discontinuities(), 0u);
}

TEST(DeviceTimeline, AJumpBeforeAnyPeriodIsKnownRestartsTheOrigin) {
  DeviceTimeline timeline;
  EXPECT_EQ(timeline.place(7.0, 10.0).placement, Placement::continuous);
  const auto p = timeline.place(0.0, 10.02);
  EXPECT_EQ(p.placement, Placement::restarted);
  EXPECT_NEAR(p.t_s, 7.02, 1e-12);  // by the host's step
  EXPECT_NEAR(timeline.place(0.01, 10.03).t_s, 7.03, 1e-12);
}

TEST(DeviceTimeline, AFirstSampleWithoutATimeIsUnplacedAndAReconnectContinuesByTheHostsClock) {
  DeviceTimeline timeline;
  EXPECT_EQ(timeline.place(std::nan(""), 1.0).placement, Placement::unplaced);
  EXPECT_EQ(timeline.place(2.0, 1.01).t_s, 2.0);
  EXPECT_EQ(timeline.place(2.01, 1.02).t_s, 2.01);
  timeline.restart();  // the device came back after 3 s with its clock at 0
  const auto p = timeline.place(0.0, 4.02);
  EXPECT_EQ(p.placement, Placement::continuous);
  EXPECT_NEAR(p.t_s, 5.01, 1e-12);
  EXPECT_NEAR(timeline.place(0.01, 4.03).t_s, 5.02, 1e-12);
  EXPECT_EQ(timeline.discontinuities(), 0u);
}

}  // namespace
}  // namespace imutrack
