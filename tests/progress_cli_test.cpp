// Progress where work is long: on a terminal, replay --batch, --offline, calibrate multipos and
// allan say how far they are (and clear the line when done); into a pipe or file, nothing of it.
#include <gtest/gtest.h>

#include <string>

#include "support/run_command.hpp"

namespace imutrack {
namespace {

const std::string kRecordings = std::string(IMUTRACK_SOURCE_DIR) + "/recordings";

struct Case {
  std::string args;
  std::string progress;  ///< what the terminal shows of it
};

const Case kCases[] = {
    {"replay --batch " + kRecordings + "/broad -j 2", "replaying logs: 9/9 (100%)"},
    {"replay " + kRecordings + "/broad/02_undisturbed_slow_rotation_B.csv.gz --offline",
     "smoothing: 0/53240 (0%)"},
    {"calibrate multipos " + kRecordings +
         "/imu_tk_xsens/xsens_raw_counts.csv.gz --raw --gravity 9.81744 --initial-rest 50",
     "fitting the gyro to 37 turns"},
    {"allan " + kRecordings + "/xio_fusion/sensor_data.csv.gz", "computing az (6 of 6)"},
};

TEST(ProgressCli, ShownOnATerminalAndClearedWhenDone) {
  for (const Case& c : kCases) {
    if (c.args.starts_with("calibrate") && !IMUTRACK_WITH_CALIBRATION) continue;
    const auto r = testing::run_imutrack_on_terminal(c.args);
    EXPECT_EQ(r.exit_code, 0) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.progress), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.rfind("\r\033[K"), std::string::npos) << "the line is cleared: " << c.args;
  }
}

TEST(ProgressCli, NothingOfItIntoAPipe) {
  for (const Case& c : kCases) {
    if (c.args.starts_with("calibrate") && !IMUTRACK_WITH_CALIBRATION) continue;
    const auto r = testing::run_imutrack(c.args);
    EXPECT_EQ(r.exit_code, 0) << c.args << "\n" << r.err;
    EXPECT_EQ(r.err.find(c.progress), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_EQ(r.err.find('\r'), std::string::npos) << c.args << "\n" << r.err;
  }
}

}  // namespace
}  // namespace imutrack
