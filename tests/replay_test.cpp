// `imutrack replay` in-process: real recordings scored against truth, synthetic streams against
// their closed form, and resampling at query times.
#include "imutrack/replay/replay.hpp"

#include <gtest/gtest.h>

#include <ostream>

#include <cmath>
#include <numbers>
#include <sstream>

#include "imutrack/logs/csv_table_reader.hpp"
#include "imutrack/logs/sample_log_writer.hpp"
#include "support/orientation_rows.hpp"
#include "support/temp_dir.hpp"

namespace imutrack {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;
using testing::read_orientation;

const std::string kRecordings = std::string(IMUTRACK_SOURCE_DIR) + "/recordings/broad/";

struct BroadTrial {
  const char* name;
  double rest_end_s;  ///< the initial rest used for the bias ends here (before motion starts)
  // Our scores, RMS over the movement phase, degrees: total, heading, inclination.
  double total, heading, inclination;
  // The published figure for the same method (recordings/README.md): exact gyro-only exp map,
  // bias = mean of the initial rest.
  double published_total;
};

// Names the case in test listings (instead of a dump of its bytes).
void PrintTo(const BroadTrial& c, std::ostream* os) {
  *os << c.name;
}

class BroadReplay : public ::testing::TestWithParam<BroadTrial> {
 protected:
  // The trial's log, truth and movement segments, scored as the benchmark does.
  static ReplayOptions scored_replay(const BroadTrial& trial) {
    ReplayOptions options;
    const std::string base = kRecordings + trial.name;
    options.log_path = base + ".csv.gz";
    options.truth_path = base + "_truth.csv.gz";
    options.segments_path = base + "_movement_segments.csv";
    options.tracker.mode = TrackingMode::gyro;
    return options;
  }
};

TEST_P(BroadReplay, GyroOnlyWithRestBiasScoresAsPublished) {
  const BroadTrial& trial = GetParam();
  ReplayOptions options = scored_replay(trial);
  options.bias_window = TimeWindow{0.0, trial.rest_end_s};
  const ReplayReport report = run_replay(options);
  ASSERT_TRUE(report.score);
  const ReplayScore& s = *report.score;
  std::printf("%s: total %.3f, heading %.3f, inclination %.3f deg over %llu rows\n", trial.name,
              s.rms.total_deg(), s.rms.heading_deg(), s.rms.inclination_deg(),
              static_cast<unsigned long long>(s.rms.count()));
  EXPECT_EQ(report.counters.integrated + 1, report.counters.samples);
  EXPECT_GT(s.rms.count(), 30000u);
  EXPECT_NEAR(s.rms.total_deg(), trial.total, 0.005);
  EXPECT_NEAR(s.rms.heading_deg(), trial.heading, 0.005);
  EXPECT_NEAR(s.rms.inclination_deg(), trial.inclination, 0.005);
  EXPECT_NEAR(s.rms.total_deg(), trial.published_total, 0.01);
  // The bias of BROAD's sensor is about [3.5, 2.1, -4.0] mrad/s (recordings/README.md).
  EXPECT_LT((report.gyro_bias_rad_s - Vector3d(3.5e-3, 2.1e-3, -4.0e-3)).norm(), 0.2e-3);
}

TEST_P(BroadReplay, WithoutTheBiasTheErrorIsManyTimesLarger) {
  const BroadTrial& trial = GetParam();
  const ReplayReport report = run_replay(scored_replay(trial));
  EXPECT_GT(report.score->rms.total_deg(), 3 * trial.total);
}

INSTANTIATE_TEST_SUITE_P(
    Trials, BroadReplay,
    ::testing::Values(BroadTrial{"02_undisturbed_slow_rotation_B", 38.0, 3.901, 0.758, 3.826, 3.90},
                      BroadTrial{"07_undisturbed_fast_rotation_B", 24.5, 3.105, 1.750, 2.565,
                                 3.10}),
    [](const auto& test_case) { return std::string(test_case.param.name).substr(0, 2); });

// A steady turn logged with jittered and gapped timestamps: every output row must match the
// closed form over the integrated time.
TEST(Replay, SyntheticJitteredAndGappedStreamMatchesTheClosedForm) {
  testing::TempDir dir;
  const Vector3d omega(0.3, -0.2, 0.9);
  const auto log = dir.file("steady.csv");
  std::vector<double> times;
  {
    SampleLogWriter writer(log, {});
    double t = 10.0;
    for (int k = 0; k < 3000; ++k) {
      t += (k % 500 == 499) ? 2.0 : 0.01 * (1.0 + 0.3 * std::sin(k * 1.7));
      times.push_back(t);
      ImuSample s;
      s.t_s = t;
      s.gyro_rad_s = omega;
      writer.write(s);
    }
    writer.close();
  }
  ReplayOptions options;
  options.log_path = log;
  options.output_path = dir.file("out.csv");
  const ReplayReport report = run_replay(options);
  EXPECT_EQ(report.counters.gaps, 6u);  // at k = 499, 999, ..., 2999
  const auto rows = read_orientation(options.output_path);
  ASSERT_EQ(rows.size(), times.size());
  double integrated = 0.0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    if (k > 0 && !(rows[k].status & kStatusGap)) integrated += times[k] - times[k - 1];
    EXPECT_EQ(rows[k].t_s, std::round(times[k] * 1e9) / 1e9);
    // 9 printed decimals bound the agreement to about 1e-9 per component.
    ASSERT_LT(
        s3::rotation_angle(rows[k].q.normalized(), s3::exp_half<double>(omega * integrated / 2)),
        1e-8)
        << "row " << k;
  }
}

TEST(Replay, AtQueryTimesInterpolatesAlongTheGeodesicAndAnswersEveryQuery) {
  testing::TempDir dir;
  const Vector3d omega(0.0, 0.0, 2.0);
  const auto log = dir.file("turn.csv");
  {
    SampleLogWriter writer(log, {});
    for (int k = 0; k <= 100; ++k) {
      ImuSample s;
      s.t_s = 0.02 * k;
      s.gyro_rad_s = omega;
      writer.write(s);
    }
    writer.close();
  }
  const auto queries = dir.write("at.csv", "t_s\n-1\n0\n0.013\n0.5\n0.5\n1.999\n2.0\n2.5\n");
  ReplayOptions options;
  options.log_path = log;
  options.at_path = queries;
  options.output_path = dir.file("at_out.csv");
  const ReplayReport report = run_replay(options);
  EXPECT_EQ(report.rows_written, 8u);
  const auto rows = read_orientation(options.output_path);
  ASSERT_EQ(rows.size(), 8u);
  const double expected_t[] = {-1, 0, 0.013, 0.5, 0.5, 1.999, 2.0, 2.5};
  for (std::size_t k = 0; k < rows.size(); ++k) {
    EXPECT_EQ(rows[k].t_s, expected_t[k]);
    const bool outside = expected_t[k] < 0 || expected_t[k] > 2.0;
    EXPECT_EQ((rows[k].status & kStatusOutOfRange) != 0, outside) << k;
    if (outside) {
      EXPECT_TRUE(std::isnan(rows[k].q.w()));
      continue;
    }
    // Constant rate: the geodesic between samples is the motion itself.
    EXPECT_LT(
        s3::rotation_angle(rows[k].q.normalized(), s3::exp_half<double>(omega * expected_t[k] / 2)),
        1e-8)
        << k;
  }
  EXPECT_TRUE(rows[2].status & kStatusInterpolated);
  EXPECT_FALSE(rows[3].status & kStatusInterpolated);  // 0.5 s is a sample time
}

TEST(Replay, InitFromTruthStartsAtTheFirstValidTruthRow) {
  testing::TempDir dir;
  const auto log = dir.write("still.csv", "t_s,gx,gy,gz\n0,0,0,0\n0.1,0,0,0\n0.2,0,0,0\n");
  const Quaterniond q = s3::exp_half<double>(Vector3d(0.3, 0.1, -0.2));
  std::ostringstream truth;
  truth.precision(17);
  truth << "t_s,qw,qx,qy,qz\n0,nan,nan,nan,nan\n";
  for (double t : {0.1, 0.2}) {
    truth << t << "," << q.w() << "," << q.x() << "," << q.y() << "," << q.z() << "\n";
  }
  ReplayOptions options;
  options.log_path = log;
  options.truth_path = dir.write("truth.csv", truth.str());
  options.init_from_truth = true;
  options.alignment = ScoreAlignment::none;
  const ReplayReport report = run_replay(options);
  EXPECT_LT(s3::rotation_angle(report.final_orientation, q), 1e-12);
  EXPECT_EQ(report.score->rms.count(), 2u);
  EXPECT_LT(report.score->rms.total_deg(), 1e-9);
}

// The pipeline (a reader thread, the tracker, a writer thread) changes when the work is done, not
// what it gives: the same file to the byte and the same score, live and offline, scored and
// written at query times.
TEST(Replay, ThePipelineWritesWhatOneThreadWrites) {
  testing::TempDir dir;
  const std::string trial = kRecordings + "24_disturbed_tapping_A";
  const auto queries = dir.write("at.csv", "t_s\n0.5\n10.25\n100\n150.125\n500\n");
  for (const bool offline : {false, true}) {
    for (const bool at_queries : {false, true}) {
      std::string files[2];
      double scores[2];
      for (const bool pipelined : {false, true}) {
        ReplayOptions options;
        options.log_path = trial + ".csv.gz";
        options.truth_path = trial + "_truth.csv.gz";
        options.tracker.mode = TrackingMode::nine_d;
        options.offline = offline;
        options.pipelined = pipelined;
        if (at_queries) options.at_path = queries;
        options.output_path = dir.file(pipelined ? "threads.csv" : "one.csv");
        const ReplayReport report = run_replay(options);
        files[pipelined] = testing::read_file(options.output_path);
        scores[pipelined] = report.score->rms.total_deg();
      }
      EXPECT_FALSE(files[0].empty());
      EXPECT_EQ(files[0], files[1]) << "offline " << offline << ", at " << at_queries;
      EXPECT_EQ(scores[0], scores[1]);
    }
  }
}

}  // namespace
}  // namespace imutrack
