// replay --time: a log whose logger rounded, stalled and repeated its time column replays as the
// clean log of the same samples does.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "imutrack/logs/io_error.hpp"
#include "imutrack/logs/sample_log_writer.hpp"
#include "imutrack/replay/replay.hpp"
#include "imutrack/tracker/s3.hpp"
#include "support/orientation_rows.hpp"
#include "support/synthetic_motion.hpp"
#include "support/temp_dir.hpp"

namespace imutrack {
namespace {

using testing::read_orientation;

constexpr double kRateHz = 90.1;

// A fast coning motion (the rate's axis turns by 0.57 rad in a 190 ms stall) with gravity and
// field, 9-axis, at a logger's odd rate.
std::vector<ImuSample> motion_samples() {
  const testing::ConingMotion motion{0.5, 3.0};
  std::vector<ImuSample> samples = testing::coning_samples(motion, kRateHz, 150);
  testing::add_gravity_and_field(motion, samples);
  return samples;
}

// What a host's logger writes for them: a stall of 190 ms every 1500 rows (the rows it missed
// stamped together when it resumes, `burst_step_s` apart), then every time rounded to
// `round_s` (0: not rounded).
std::vector<ImuSample> as_logged(std::vector<ImuSample> samples, double burst_step_s,
                                 double round_s) {
  for (std::size_t i = 0; i < samples.size(); i += 1500) {
    const double until = samples[i].t_s + 0.19;
    for (std::size_t j = i; j < samples.size() && samples[j].t_s < until; ++j)
      samples[j].t_s = until + static_cast<double>(j - i) * burst_step_s;
  }
  for (ImuSample& s : samples) {
    if (round_s > 0) s.t_s = std::round(s.t_s / round_s) * round_s;
  }
  return samples;
}

std::string write_log(const testing::TempDir& dir, const std::string& name,
                      const std::vector<ImuSample>& samples) {
  const std::string path = dir.file(name);
  SampleLogWriter writer(path, SampleLogLayout{true, true});
  for (const ImuSample& s : samples) writer.write(s);
  writer.close();
  return path;
}

struct Replayed {
  std::vector<testing::OrientationRow> rows;
  ReplayReport report;
};

Replayed replay(const std::string& log, TrackingMode mode, TimeBase base) {
  ReplayOptions options;
  options.log_path = log;
  options.output_path = log + "." + tracking_mode_name(mode) + ".out.csv";
  options.tracker.mode = mode;
  options.time_base = base;
  Replayed r;
  r.report = run_replay(options);
  r.rows = read_orientation(options.output_path);
  return r;
}

// The largest angle between the two replays' orientations, row by row, degrees.
double worst_angle_deg(const Replayed& a, const Replayed& b) {
  EXPECT_EQ(a.rows.size(), b.rows.size());
  double worst = 0;
  for (std::size_t i = 0; i < std::min(a.rows.size(), b.rows.size()); ++i) {
    worst = std::max(worst, s3::rotation_angle(a.rows[i].q.normalized(), b.rows[i].q.normalized()));
  }
  return worst * 180 / std::numbers::pi;
}

TEST(LogTimeReplay, ARoundedStalledRepeatedLogReplaysWithinAFifthOfADegreeOfTheCleanOne) {
  testing::TempDir dir;
  const std::vector<ImuSample> samples = motion_samples();
  const std::string clean = write_log(dir, "clean.csv", samples);
  const std::string logged = write_log(dir, "logged.csv", as_logged(samples, 0, 0.01));
  for (const TrackingMode mode : {TrackingMode::six_d, TrackingMode::nine_d}) {
    SCOPED_TRACE(tracking_mode_name(mode));
    const Replayed reference = replay(clean, mode, TimeBase::automatic);
    EXPECT_EQ(reference.report.time_note, "");
    const Replayed fitted = replay(logged, mode, TimeBase::automatic);
    EXPECT_LT(worst_angle_deg(fitted, reference), 0.2);
    EXPECT_NE(fitted.report.time_note.find("time column rounded to 10 ms"), std::string::npos)
        << fitted.report.time_note;
    EXPECT_NE(fitted.report.time_note.find("10 stalls: fitted a 90.10 Hz clock"), std::string::npos)
        << fitted.report.time_note;
    EXPECT_EQ(fitted.report.counters.rejected_time, 0u);
  }
  // As given, the log's repeated times are an error on the line of the first one.
  try {
    replay(logged, TrackingMode::nine_d, TimeBase::as_given);
    ADD_FAILURE() << "as-given replayed a log whose time repeats";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("logged.csv:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("time must increase"), std::string::npos) << e.what();
  }
}

TEST(LogTimeReplay, StalledBurstsAsGivenAreDegreesOffWhereTheFittedClockIsNot) {
  testing::TempDir dir;
  const std::vector<ImuSample> samples = motion_samples();
  const Replayed reference =
      replay(write_log(dir, "clean.csv", samples), TrackingMode::nine_d, TimeBase::automatic);
  // Rows stamped 50 µs apart after each stall: a log as-given can be read.
  const std::string logged = write_log(dir, "bursts.csv", as_logged(samples, 50e-6, 0));
  const Replayed given = replay(logged, TrackingMode::nine_d, TimeBase::as_given);
  const Replayed fitted = replay(logged, TrackingMode::nine_d, TimeBase::automatic);
  EXPECT_GT(worst_angle_deg(given, reference), 1.0);  // 16.5 measured
  EXPECT_LT(worst_angle_deg(fitted, reference), 0.2);
  EXPECT_NE(fitted.report.time_note.find("time column 10 stalls"), std::string::npos)
      << fitted.report.time_note;
}

}  // namespace
}  // namespace imutrack
