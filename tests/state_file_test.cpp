// `run --state-file`: what the tracker learned about its sensor is saved at stop, and a daemon
// started again on the same device and calibration starts from it instead of learning its bias
// again; a file saved for another device, protocol or calibration is not applied, and a damaged
// one is refused by the field it lacks.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdio>
#include <fstream>
#include <string>

#include "imutrack/daemon/estimate_message.hpp"
#include "imutrack/daemon/protocol_client.hpp"
#include "imutrack/daemon/state_file.hpp"
#include "imutrack/logs/io_error.hpp"
#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

namespace imutrack {
namespace {

using daemon::SavedState;

daemon::DaemonConfig config_for(const std::string& device) {
  daemon::DaemonConfig c;
  c.device = device;
  c.protocol = "mip";
  return c;
}

SavedState learned_on(const daemon::DaemonConfig& config, const Eigen::Vector3d& bias) {
  SavedState s;
  s.saved_utc = "2026-12-23T22:40:00Z";
  s.device = config.device;
  s.protocol = config.protocol;
  s.samples = 1234;
  s.calibration_bias_rad_s = config.tracker.gyro_bias_rad_s;
  s.gyro_matrix = config.tracker.gyro_matrix;
  s.learned = {bias, 2e-4, 3e-4, 0.001, 4e-4};
  return s;
}

TEST(StateFile, WhatIsWrittenIsReadBackExactly) {
  testing::TempDir dir;
  auto config = config_for("/dev/ttyUSB0");
  config.tracker.gyro_bias_rad_s = Eigen::Vector3d(0.1 / 3, -0.2 / 7, 1e-17);
  config.tracker.gyro_matrix(0, 1) = 1.0 / 3;
  const SavedState saved =
      learned_on(config, config.tracker.gyro_bias_rad_s + Eigen::Vector3d(0.01 / 3, 0.02, -0.01));
  daemon::write_state_file(dir.file("state.json"), saved);
  const SavedState read = daemon::read_state_file(dir.file("state.json"));
  EXPECT_EQ(read.saved_utc, saved.saved_utc);
  EXPECT_EQ(read.device, saved.device);
  EXPECT_EQ(read.samples, saved.samples);
  EXPECT_EQ(read.calibration_bias_rad_s, saved.calibration_bias_rad_s);
  EXPECT_EQ(read.gyro_matrix, saved.gyro_matrix);
  EXPECT_EQ(read.learned.gyro_bias_rad_s, saved.learned.gyro_bias_rad_s);
  EXPECT_EQ(read.learned.bias_sigma_rad_s, saved.learned.bias_sigma_rad_s);
  EXPECT_EQ(read.learned.gyro_noise_rad_s, saved.learned.gyro_noise_rad_s);
  EXPECT_EQ(read.learned.gyro_scale_error, saved.learned.gyro_scale_error);
  EXPECT_EQ(read.learned.gyro_scale_sigma, saved.learned.gyro_scale_sigma);
  EXPECT_EQ(daemon::why_not_for(read, config), "");
}

TEST(StateFile, AFileForAnotherDeviceProtocolOrCalibrationDoesNotFit) {
  const auto config = config_for("/dev/ttyUSB0");
  const SavedState saved = learned_on(config, Eigen::Vector3d(0.01, 0, 0));
  EXPECT_EQ(daemon::why_not_for(saved, config), "");
  EXPECT_NE(daemon::why_not_for(saved, config_for("/dev/ttyUSB1")).find("device /dev/ttyUSB0"),
            std::string::npos);
  auto other = config;
  other.protocol = "xsens";
  EXPECT_NE(daemon::why_not_for(saved, other).find("protocol mip"), std::string::npos);
  other = config;
  other.tracker.gyro_bias_rad_s.x() = 0.001;
  EXPECT_NE(daemon::why_not_for(saved, other).find("calibration"), std::string::npos);
  other = config;
  other.tracker.gyro_matrix(2, 2) = 1.01;
  EXPECT_NE(daemon::why_not_for(saved, other).find("calibration"), std::string::npos);
  // A bias the parameters would not let the tracker learn.
  const SavedState far = learned_on(config, Eigen::Vector3d(0.05, 0, 0));
  EXPECT_NE(daemon::why_not_for(far, config).find("bias_limit_rad_s"), std::string::npos);
  other = config;
  other.tracker.drift.estimate_bias = false;
  EXPECT_NE(daemon::why_not_for(saved, other).find("estimate_bias"), std::string::npos);
}

TEST(StateFile, ADamagedFileIsRefusedByTheFieldItLacks) {
  testing::TempDir dir;
  const auto config = config_for("/dev/ttyUSB0");
  daemon::write_state_file(dir.file("good.json"), learned_on(config, Eigen::Vector3d::Zero()));
  std::ifstream in(dir.file("good.json"));
  const std::string good((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto refusal = [&](const std::string& from, const std::string& to) -> std::string {
    std::string text = good;
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    const std::string path = dir.write("bad.json", text);
    try {
      daemon::read_state_file(path);
    } catch (const IoError& e) {
      return e.what();
    }
    return "accepted";
  };
  EXPECT_NE(refusal("\"bias_sigma_rad_s\"", "\"sigma\"").find("learned.bias_sigma_rad_s"),
            std::string::npos);
  EXPECT_NE(refusal("\"imutrack_state\": 1", "\"imutrack_state\": 2").find("imutrack_state"),
            std::string::npos);
  EXPECT_NE(refusal("\"protocol\": \"mip\"", "\"protocol\": 3").find("protocol: expected a string"),
            std::string::npos);
  EXPECT_NE(
      refusal("\"samples\": 1234", "\"samples\": -1").find("samples: expected a whole number"),
      std::string::npos);
  EXPECT_NE(refusal("{", "[").find("bad.json"), std::string::npos);
}

// The daemon end to end, on an emulated MIP IMU resting with a gyro bias.
class StateFileDaemon : public ::testing::Test {
 protected:
  static constexpr double kBiasX = 0.012, kBiasY = -0.007, kBiasZ = 0.004;  // rad/s

  void SetUp() override {
    std::string play = "t_s,gx,gy,gz,ax,ay,az\n";
    char row[96];
    for (int k = 0; k < 1000; ++k) {
      std::snprintf(row, sizeof row, "%.2f,%g,%g,%g,0,0,9.81\n", k * 0.01, kBiasX, kBiasY, kBiasZ);
      play += row;
    }
    dir.write("rest.csv", play);
    emulator = testing::start_imutrack({"emulate", "--protocol", "mip", "--loop", "--from",
                                        dir.file("rest.csv"), "--link", dir.file("imu")});
  }
  void TearDown() override { testing::stop_process(emulator); }

  pid_t start_daemon(const std::string& log) {
    return testing::start_imutrack(
        {"run", "--device", dir.file("imu"), "--protocol", "mip", "--listen",
         "unix:" + dir.file("imu.sock"), "--state-file", dir.file("state.json")},
        dir.file(log));
  }

  // Estimates from the daemon until `done` says so (or 20 s pass); returns the last.
  template <typename Done>
  daemon::EstimateMessage watch_until(Done done) {
    daemon::ProtocolClient client("unix:" + dir.file("imu.sock"), 0, 10.0);
    client.send("?WATCH={\"enable\":true};\n");
    daemon::EstimateMessage e;
    while (const auto att = client.wait_for("ATT", 20.0)) {
      e = *daemon::read_estimate_message(*att);
      if (done(e)) break;
    }
    return e;
  }

  testing::TempDir dir;
  pid_t emulator = -1;
};

TEST_F(StateFileDaemon, ARestartedDaemonReportsTheBiasItLearnedBefore) {
  const Eigen::Vector3d truth(kBiasX, kBiasY, kBiasZ);
  testing::ScopedProcess first(start_daemon("first.log"));
  const auto learned = watch_until(
      [&](const daemon::EstimateMessage& e) { return (e.bias_rad_s - truth).norm() < 2e-4; });
  ASSERT_LT((learned.bias_rad_s - truth).norm(), 2e-4) << "the first daemon learned no bias";
  ASSERT_EQ(first.stop(), 0);
  const SavedState saved = daemon::read_state_file(dir.file("state.json"));
  EXPECT_LT((saved.learned.gyro_bias_rad_s - truth).norm(), 2e-4);
  EXPECT_GT(saved.samples, 0u);

  // The second starts from it: its first estimates, within one correction period (0.04 s of
  // stream time), already report that bias, where a daemon without the file reports none.
  testing::ScopedProcess second(start_daemon("second.log"));
  double first_time = NAN;
  const auto early = watch_until([&](const daemon::EstimateMessage& e) {
    if (std::isnan(first_time)) first_time = e.time_s;
    EXPECT_LT((e.bias_rad_s - saved.learned.gyro_bias_rad_s).norm(), 1e-4) << e.time_s;
    return e.time_s - first_time > 0.04;
  });
  EXPECT_GT(early.time_s - first_time, 0.04);
  EXPECT_EQ(second.stop(), 0);
  EXPECT_NE(testing::read_file(dir.file("second.log")).find("state: starting from"),
            std::string::npos);
}

TEST_F(StateFileDaemon, AFileSavedForAnotherDeviceIsNotAppliedAndIsReplacedAtStop) {
  auto other = config_for("/dev/another-imu");
  const Eigen::Vector3d saved_bias(0.03, 0, 0);
  daemon::write_state_file(dir.file("state.json"), learned_on(other, saved_bias));
  testing::ScopedProcess d(start_daemon("daemon.log"));
  // Not the saved bias: the daemon learns from zero toward the emulated one, which is 0.0197 rad/s
  // from the saved one at its nearest (the client may connect after the first estimates).
  const auto first = watch_until([](const daemon::EstimateMessage&) { return true; });
  EXPECT_GT((first.bias_rad_s - saved_bias).norm(), 0.015) << first.bias_rad_s.transpose();
  EXPECT_EQ(d.stop(), 0);
  const std::string log = testing::read_file(dir.file("daemon.log"));
  EXPECT_NE(log.find("saved for device /dev/another-imu"), std::string::npos) << log;
  EXPECT_EQ(daemon::read_state_file(dir.file("state.json")).device, dir.file("imu"));
}

TEST_F(StateFileDaemon, ADamagedFileStopsTheDaemonWithItsName) {
  dir.write("state.json", "{\"imutrack_state\": 1}\n");
  const auto r = testing::run_imutrack("run --device " + dir.file("imu") +
                                       " --protocol mip --listen unix:" + dir.file("imu.sock") +
                                       " --state-file " + dir.file("state.json"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(dir.file("state.json") + ": saved: expected a string"), std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace imutrack
