// The command line as a user meets it: exit status, one-line diagnostics, outputs left readable.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <ostream>
#include <sstream>

#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

namespace imutrack {
namespace {

using testing::run_imutrack;
using testing::TempDir;

std::size_t count_lines(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

bool is_one_line(const std::string& text) {
  return count_lines(text) == 1 && !text.empty() && text.back() == '\n';
}

TEST(ReplayCli, PrintsTheScoreOfABundledRecording) {
  const std::string base =
      std::string(IMUTRACK_SOURCE_DIR) + "/recordings/broad/07_undisturbed_fast_rotation_B";
  const auto r =
      run_imutrack("replay " + base + ".csv.gz --mode gyro --bias-window 0:24.5 --truth " + base +
                   "_truth.csv.gz --segments " + base + "_movement_segments.csv");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("RMS error: total 3.105 deg, heading 1.750 deg, inclination 2.565 deg"),
            std::string::npos)
      << r.out;
}

TEST(ReplayCli, WritesOrientationToStdoutAndTheReportToStderr) {
  TempDir dir;
  const auto log = dir.write("l.csv", "t_s,gx,gy,gz\n0,0,0,1\n0.5,0,0,1\n");
  const auto r = run_imutrack("replay " + log + " -o -");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out,
            "t_s,qw,qx,qy,qz,wx,wy,wz,bx,by,bz,status\n"
            "0.000000000,1.000000000,0.000000000,0.000000000,0.000000000,0.000000000,0.000000000,"
            "1.000000000,0.000000000,0.000000000,0.000000000,1\n"
            // 1 rad/s about z for 0.5 s: 0.5 rad, q = (cos 0.25, 0, 0, sin 0.25).
            "0.500000000,0.968912422,0.000000000,0.000000000,0.247403959,0.000000000,0.000000000,"
            "1.000000000,0.000000000,0.000000000,0.000000000,0\n");
  EXPECT_NE(r.err.find("replayed 2 samples"), std::string::npos) << r.err;
}

TEST(ReplayCli, ARateNoImuReportsIsRefusedCountedAndNeverPoisonsTheOutput) {
  TempDir dir;
  std::ostringstream text;
  text << "t_s,gx,gy,gz\n";
  for (int k = 0; k < 1000; ++k) text << k * 0.01 << (k == 500 ? ",1e200" : ",0.1") << ",0,0\n";
  const auto out = dir.file("out.csv");
  const auto r = run_imutrack("replay " + dir.write("spike.csv", text.str()) + " -o " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("998 integrated, 1 refused (a rate beyond any IMU's range)"),
            std::string::npos)
      << r.out;
  const std::string written = testing::read_file(out);
  EXPECT_EQ(written.find("nan"), std::string::npos);
  EXPECT_EQ(count_lines(written), 1u + 999u);  // the refused sample is not written
}

TEST(ReplayCli, MalformedRowStopsWithOneLineAndLeavesThePreviousOutputAsItWas) {
  TempDir dir;
  std::ostringstream text;
  text << "t_s,gx,gy,gz\n";
  for (int k = 0; k < 50000; ++k) text << k * 0.001 << ",0.1,0.2,0.3\n";
  text << "50,0.1,oops,0.3\n";
  const auto log = dir.write("bad.csv", text.str());
  const auto out = dir.write("out.csv", "t_s,qw,qx,qy,qz,wx,wy,wz,bx,by,bz,status\nprevious run\n");
  const auto r = run_imutrack("replay " + log + " -o " + out);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(is_one_line(r.err)) << r.err;
  EXPECT_NE(r.err.find("imutrack replay: error: " + log +
                       ":50002: column 3 (gy): expected a number, got \"oops\""),
            std::string::npos)
      << r.err;
  // The 50,000 rows before the bad one went to a temporary file, removed: the output is the
  // previous run's, whole, and nothing else is left in the folder.
  EXPECT_EQ(testing::read_file(out), "t_s,qw,qx,qy,qz,wx,wy,wz,bx,by,bz,status\nprevious run\n");
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
    ++files;
    EXPECT_TRUE(entry.path().filename() == "bad.csv" || entry.path().filename() == "out.csv")
        << entry.path();
  }
  EXPECT_EQ(files, 2u);
}

TEST(ReplayCli, ACutLastRowIsReportedAndNotReadAsData) {
  TempDir dir;
  // What a writer killed mid-row leaves: the last number cut short, no newline.
  const auto log =
      dir.write("cut.csv", "t_s,gx,gy,gz\n0,0.1,0,0\n0.01,0.1,0,0\n0.02,0.1,0,-41.0542");
  const auto out = dir.file("out.csv");
  const auto r = run_imutrack("replay " + log + " -o " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: " + log + ":4: the last row has no newline"), std::string::npos)
      << r.err;
  EXPECT_NE(r.out.find("replayed 2 samples"), std::string::npos) << r.out;
  EXPECT_EQ(count_lines(testing::read_file(out)), 1u + 2u);
  // The same rows with the final newline are all read, without a warning.
  const auto whole =
      dir.write("whole.csv", "t_s,gx,gy,gz\n0,0.1,0,0\n0.01,0.1,0,0\n0.02,0.1,0,-41.0542\n");
  const auto w = run_imutrack("replay " + whole);
  EXPECT_EQ(w.err.find("warning"), std::string::npos) << w.err;
  EXPECT_NE(w.out.find("replayed 3 samples"), std::string::npos) << w.out;
}

TEST(ReplayCli, MissingInputNeverTouchesAnExistingOutput) {
  TempDir dir;
  const auto out = dir.write("keep.csv", "precious\n");
  const auto r = run_imutrack("replay " + dir.file("absent.csv") + " -o " + out);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(is_one_line(r.err)) << r.err;
  EXPECT_NE(r.err.find("absent.csv: cannot open: No such file or directory"), std::string::npos)
      << r.err;
  EXPECT_EQ(testing::read_file(out), "precious\n");
}

TEST(ReplayCli, OfflineReadsTheWholeLogBeforeTouchingTheOutput) {
  TempDir dir;
  const auto log = dir.write("bad.csv",
                             "t_s,gx,gy,gz,ax,ay,az\n0,0,0,0,0,0,9.8\n0.01,0,0,0,0,0,9.8\n"
                             "0.02,0,x,0,0,0,9.8\n");
  const auto out = dir.write("keep.csv", "precious\n");
  const auto r = run_imutrack("replay " + log + " --offline -o " + out);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(is_one_line(r.err)) << r.err;
  EXPECT_NE(r.err.find(log + ":4: column 3 (gy)"), std::string::npos) << r.err;
  EXPECT_EQ(testing::read_file(out), "precious\n");
}

// The outputs are written on a thread of their own: a write that fails there stops the replay
// as one on the tracker's thread would.
TEST(ReplayCli, AWriteThatFailsStopsTheReplayWithOneLine) {
  const std::string log =
      std::string(IMUTRACK_SOURCE_DIR) + "/recordings/broad/07_undisturbed_fast_rotation_B.csv.gz";
  for (const char* mode : {"9d", "9d --offline"}) {
    const auto r = run_imutrack("replay " + log + " --mode " + mode + " -o /dev/full");
    EXPECT_EQ(r.exit_code, 1) << mode;
    EXPECT_TRUE(is_one_line(r.err)) << r.err;
    EXPECT_EQ(r.err, "imutrack replay: error: /dev/full: write failed: No space left on device\n");
  }
}

// --offline spools the log to a temporary file in $TMPDIR; a folder it cannot use is named, and
// the output is left as it was.
TEST(ReplayCli, OfflineNamesTheFolderItCannotSpoolTo) {
  TempDir dir;
  const auto log =
      dir.write("l.csv", "t_s,gx,gy,gz,ax,ay,az\n0,0,0,0,0,0,9.8\n0.01,0,0,0,0,0,9.8\n");
  const auto out = dir.write("keep.csv", "precious\n");
  const std::string missing = dir.file("no-such-folder");
  const auto r = testing::run_command("TMPDIR=" + missing + " " + IMUTRACK_BINARY + " replay " +
                                      log + " --offline -o " + out);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "imutrack replay: error: " + missing +
                       ": the offline smoother's temporary file ($TMPDIR, else /tmp): cannot make "
                       "it: No such file or directory\n");
  EXPECT_EQ(testing::read_file(out), "precious\n");
  // Spooled where it can, the file is gone when the replay is: the folder holds the log and the
  // output alone.
  const auto ok = testing::run_command("TMPDIR=" + dir.path().string() + " " + IMUTRACK_BINARY +
                                       " replay " + log + " --offline -o " + out);
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.path()), {}), 2);
}

struct UsageCase {
  const char* name;
  const char* args;      // after "replay LOG"
  const char* expected;  // in stderr
};

// Names the case in test listings (instead of a dump of its bytes).
void PrintTo(const UsageCase& c, std::ostream* os) {
  *os << c.name;
}

class ReplayUsage : public ::testing::TestWithParam<UsageCase> {};

TEST_P(ReplayUsage, IsRefusedWithExitTwo) {
  TempDir dir;
  const auto log = dir.write("l.csv", "t_s,gx,gy,gz\n0,0,0,1\n0.5,0,0,1\n");
  const auto r = run_imutrack("replay " + log + " " + GetParam().args);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(GetParam().expected), std::string::npos) << r.err;
  EXPECT_TRUE(is_one_line(r.err)) << r.err;
}

INSTANTIATE_TEST_SUITE_P(
    EveryCase, ReplayUsage,
    ::testing::Values(
        UsageCase{"bias_two_numbers", "--bias 1,2",
                  "--bias: expected three numbers bx,by,bz in rad/s, got \"1,2\""},
        UsageCase{"bias_text", "--bias a,b,c", "--bias: expected three numbers"},
        UsageCase{"init_not_unit", "--init 1,1,0,0", "--init: expected a unit quaternion"},
        UsageCase{"window_backwards", "--bias-window 5:1", "--bias-window: expected T0:T1 with T1"},
        UsageCase{"window_empty", "--bias-window 100:200", "no sample of"},
        UsageCase{"integrator", "--integrator third", "--integrator"},
        UsageCase{"segments_without_truth", "--segments s.csv",
                  "--segments: needs --truth or --truth-from-message"},
        UsageCase{"init_from_truth_without_truth", "--init-from-truth",
                  "--init-from-truth: needs --truth"},
        UsageCase{"at_without_output", "--at t.csv", "--at: needs -o"},
        UsageCase{"bias_and_window", "--bias 0,0,0 --bias-window 0:1", "excludes"},
        UsageCase{"mode_unknown", "--mode 7d", "--mode"},
        UsageCase{"mode_6d_without_accel", "--mode 6d", "has no accelerometer (ax,ay,az)"},
        UsageCase{"mode_9d_without_accel", "--mode 9d --offline", "has no accelerometer"},
        UsageCase{"tau_negative", "--tau-accel -1",
                  "--tau-accel: expected a finite number of 0 s or more, got \"-1\""},
        UsageCase{"max_gap_zero", "--max-gap 0",
                  "--max-gap: expected a number above 0 s (inf: no limit)"},
        UsageCase{"drift_unknown", "--drift rest_min=3", "--drift: expected NAME=VALUE with NAME"},
        UsageCase{"drift_own_flag", "--drift tau_accel_s=2",
                  "--drift: tau_accel_s has its own flag, --tau-accel"},
        UsageCase{"drift_negative", "--drift rest_min_s=-1",
                  "--drift: rest_min_s: expected a finite number of 0 s or more"}),
    [](const auto& test_case) { return std::string(test_case.param.name); });

TEST(ReplayCli, ModesAndOfflineOnABundledRecording) {
  const std::string base =
      std::string(IMUTRACK_SOURCE_DIR) + "/recordings/broad/02_undisturbed_slow_rotation_B";
  const std::string scored =
      " --truth " + base + "_truth.csv.gz --segments " + base + "_movement_segments.csv";
  // auto picks 9d for a log with accel and mag, and scores it unaligned.
  const auto nine = run_imutrack("replay " + base + ".csv.gz" + scored);
  ASSERT_EQ(nine.exit_code, 0) << nine.err;
  EXPECT_NE(nine.out.find("mode: 9d"), std::string::npos) << nine.out;
  EXPECT_EQ(nine.out.find("aligned to truth"), std::string::npos) << nine.out;
  EXPECT_NE(nine.out.find("RMS error: total 1.2"), std::string::npos) << nine.out;
  const auto six = run_imutrack("replay " + base + ".csv.gz --mode 6d" + scored);
  EXPECT_NE(six.out.find("mode: 6d"), std::string::npos) << six.out;
  EXPECT_NE(six.out.find("aligned to truth"), std::string::npos) << six.out;
  const auto offline = run_imutrack("replay " + base + ".csv.gz --offline" + scored);
  EXPECT_NE(offline.out.find("RMS error: total 0.7"), std::string::npos) << offline.out;
  // Every other parameter by name: a zero bias limit keeps the bias where it started.
  const auto pinned = run_imutrack("replay --drift bias_limit_rad_s=0 " + base + ".csv.gz");
  EXPECT_NE(nine.out.find("gyro bias: 0.198, 0.111, -0.226 deg/s"), std::string::npos) << nine.out;
  EXPECT_NE(pinned.out.find("gyro bias: 0.000, 0.000, 0.000 deg/s"), std::string::npos)
      << pinned.out << pinned.err;
  // The correction period too: a correction at every sample moves the score by thousandths.
  const auto every_sample =
      run_imutrack("replay --drift correction_period_s=0 " + base + ".csv.gz" + scored);
  const auto rms_line = [](const std::string& out) {
    const auto at = out.find("RMS error");
    return at == std::string::npos ? std::string() : out.substr(at, out.find('\n', at) - at);
  };
  EXPECT_NE(rms_line(every_sample.out).find("RMS error: total 1.28"), std::string::npos)
      << every_sample.out << every_sample.err;
  EXPECT_NE(rms_line(every_sample.out), rms_line(nine.out));
}

TEST(ReplayCli, TruthErrorsNameTheTruthFile) {
  TempDir dir;
  const auto log = dir.write("l.csv", "t_s,gx,gy,gz\n0,0,0,1\n0.5,0,0,1\n");
  const auto truth = dir.write("t.csv", "t_s,qw,qx,qy\n0,1,0,0\n");
  const auto r = run_imutrack("replay " + log + " --truth " + truth);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(is_one_line(r.err)) << r.err;
  EXPECT_NE(r.err.find(truth + ":1: missing column \"qz\""), std::string::npos) << r.err;
}

}  // namespace
}  // namespace imutrack
