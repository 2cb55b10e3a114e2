// RegularClockFit: a time column rounded, stalled, repeated or with lost frames, re-timed onto
// the sensor's clock; a clean one left as it is.
#include "imutrack/logs/regular_clock_fit.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace imutrack {
namespace {

constexpr double kRateHz = 90.1;  // a logger's odd rate, as in the dataset the issue names
constexpr double kPeriodS = 1.0 / kRateHz;

// The sensor's own times: frame k at t0 + k T, with the frames in `lost` missing.
std::vector<double> sensor_times(std::size_t frames, const std::vector<std::size_t>& lost = {}) {
  std::vector<double> t;
  for (std::size_t k = 0; k < frames; ++k) {
    if (std::find(lost.begin(), lost.end(), k) == lost.end()) t.push_back(3.25 + k * kPeriodS);
  }
  return t;
}

// A logger's column for those times: rounded to `step_s`, with a stall every `stall_every` rows
// (the host stops reading for `stall_s`, then stamps the rows it missed at once).
std::vector<double> logged_times(const std::vector<double>& sensor, double step_s,
                                 std::size_t stall_every = 0, double stall_s = 0) {
  std::vector<double> t(sensor);
  for (std::size_t i = 0; stall_every && i < t.size(); i += stall_every) {
    const double until = t[i] + stall_s;
    for (std::size_t j = i; j < t.size() && t[j] < until; ++j) t[j] = until;
  }
  if (step_s > 0) {
    for (double& x : t) x = std::round(x / step_s) * step_s;
  }
  return t;
}

struct Fitted {
  std::vector<double> t_s;
  TimeColumnFindings findings;
};

Fitted fit(const std::vector<double>& column, TimeBase base) {
  RegularClockFit clock(base);
  Fitted out;
  ImuSample s;
  for (const double t : column) {
    s.t_s = t;
    clock.push(s);
    while (clock.pop(s)) out.t_s.push_back(s.t_s);
  }
  clock.finish();
  while (clock.pop(s)) out.t_s.push_back(s.t_s);
  out.findings = clock.findings();
  return out;
}

double worst_error(const std::vector<double>& a, const std::vector<double>& b) {
  EXPECT_EQ(a.size(), b.size());
  double worst = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    worst = std::max(worst, std::abs(a[i] - b[i]));
  return worst;
}

TEST(RegularClockFit, KeepsAColumnThatIsAlreadyRegular) {
  const std::vector<double> sensor = sensor_times(20000);
  const Fitted f = fit(sensor, TimeBase::automatic);
  ASSERT_EQ(f.t_s.size(), sensor.size());
  for (std::size_t i = 0; i < sensor.size(); ++i) ASSERT_EQ(f.t_s[i], sensor[i]) << i;
  EXPECT_EQ(f.findings.retimed_rows, 0u);
  EXPECT_EQ(describe(f.findings), "");
}

TEST(RegularClockFit, RetimesARoundedStalledColumnOntoTheSensorsClock) {
  const std::vector<double> sensor = sensor_times(20000);  // 222 s
  const std::vector<double> column = logged_times(sensor, 0.01, 1500, 0.19);
  ASSERT_GT(worst_error(column, sensor), 0.18);
  const Fitted f = fit(column, TimeBase::automatic);
  // The rounding's ±5 ms and the stalls' 190 ms, down to a fraction of a millisecond.
  EXPECT_LT(worst_error(f.t_s, sensor), 0.6e-3);
  EXPECT_EQ(f.findings.rows, sensor.size());
  EXPECT_NEAR(f.findings.rate_hz, kRateHz, 1e-3);
  EXPECT_EQ(f.findings.stalls, 14u);
  EXPECT_GT(f.findings.repeated_times, 14u * 10);  // each stall's burst shares one time
  EXPECT_EQ(f.findings.gaps, 0u);
  EXPECT_DOUBLE_EQ(f.findings.resolution_s, 0.01);
  EXPECT_NE(describe(f.findings).find("time column rounded to 10 ms"), std::string::npos)
      << describe(f.findings);
  EXPECT_NE(describe(f.findings).find("14 stalls: fitted a 90.10 Hz clock"), std::string::npos)
      << describe(f.findings);
}

TEST(RegularClockFit, RetimesOnlyWhereTheColumnGoesBad) {
  // Exact for the first 100 s, then rounded to 10 ms (the dataset's logger did that).
  const std::vector<double> sensor = sensor_times(20000);
  std::vector<double> column = sensor;
  for (double& t : column) {
    if (t > 100) t = std::round(t / 0.01) * 0.01;
  }
  const Fitted f = fit(column, TimeBase::automatic);
  EXPECT_LT(worst_error(f.t_s, sensor), 0.6e-3);
  std::size_t kept = 0;
  for (std::size_t i = 0; i < sensor.size() && sensor[i] < 95; ++i) kept += f.t_s[i] == sensor[i];
  EXPECT_EQ(kept, static_cast<std::size_t>(std::ceil((95 - 3.25) * kRateHz)));
}

TEST(RegularClockFit, KeepsLostFramesAsGaps) {
  const std::vector<std::size_t> lost{5000, 5001, 5002, 12000};
  const std::vector<double> sensor = sensor_times(20000, lost);
  const Fitted f = fit(logged_times(sensor, 0.01, 1500, 0.19), TimeBase::automatic);
  EXPECT_LT(worst_error(f.t_s, sensor), 0.6e-3);
  EXPECT_EQ(f.findings.gaps, 2u);
  EXPECT_EQ(f.findings.frames_lost, 4u);
  EXPECT_NE(describe(f.findings).find("2 gaps (4 frames lost) kept"), std::string::npos);
}

TEST(RegularClockFit, RegularRetimesJitterThatAutomaticKeeps) {
  // Unevenly spaced, as a sensor whose own clock is: automatic cannot tell it from a logger's
  // delays, and keeps it.
  const std::vector<double> sensor = sensor_times(5000);
  std::vector<double> column = sensor;
  std::mt19937 random(3);
  std::uniform_real_distribution<double> jitter(-0.3 * kPeriodS, 0.3 * kPeriodS);
  for (double& t : column) t += jitter(random);
  EXPECT_EQ(fit(column, TimeBase::automatic).t_s, column);
  const Fitted regular = fit(column, TimeBase::regular);
  EXPECT_LT(worst_error(regular.t_s, sensor), 0.05 * kPeriodS);
  EXPECT_NE(describe(regular.findings).find("time column jittered: fitted"), std::string::npos)
      << describe(regular.findings);
  EXPECT_EQ(regular.findings.retimed_rows, column.size());
}

TEST(RegularClockFit, AsGivenPassesRowsThrough) {
  const std::vector<double> column = logged_times(sensor_times(3000), 0.01, 1000, 0.19);
  const Fitted f = fit(column, TimeBase::as_given);
  EXPECT_EQ(f.t_s, column);
  EXPECT_EQ(f.findings.rows, 0u);
}

TEST(RegularClockFit, ShortLogsComeThroughAndFewerThanABlocksRowsAsGiven) {
  for (const std::size_t n : {0u, 1u, 2u, 7u, 40u, 200u}) {
    const std::vector<double> sensor = sensor_times(n);
    const std::vector<double> column = logged_times(sensor, 0.01);
    const Fitted f = fit(column, TimeBase::automatic);
    ASSERT_EQ(f.t_s.size(), n);
    if (n < RegularClockFit::kMinRows) {
      EXPECT_EQ(f.t_s, column) << n;
    } else {
      EXPECT_LT(worst_error(f.t_s, sensor), 2e-3) << n;  // a fifth of the rounding
    }
  }
}

TEST(TimeBase, NamesRoundTrip) {
  for (const TimeBase b : {TimeBase::automatic, TimeBase::as_given, TimeBase::regular})
    EXPECT_EQ(parse_time_base(time_base_name(b)), b);
  EXPECT_FALSE(parse_time_base("fixed"));
}

}  // namespace
}  // namespace imutrack
