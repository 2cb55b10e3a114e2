// Hand-offs from the calibration commands to the commands that take their file: what
// `calibrate bias|multipos|mag -o CAL` writes, `replay --calibration`, `run --calibration` (and
// Python, in python/tests) take as it is, and apply. A file with only a mag section included.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "imutrack/calibration/calibration_file.hpp"
#include "imutrack/daemon/protocol_client.hpp"
#include "imutrack/logs/sample_log_writer.hpp"
#include "support/run_command.hpp"
#include "support/synthetic_motion.hpp"
#include "support/temp_dir.hpp"

namespace imutrack {
namespace {

const std::string kTrial =
    std::string(IMUTRACK_SOURCE_DIR) + "/recordings/broad/07_undisturbed_fast_rotation_B";

std::string scored(const std::string& extra) {
  return "replay " + kTrial + ".csv.gz --truth " + kTrial + "_truth.csv.gz --segments " + kTrial +
         "_movement_segments.csv " + extra;
}

std::string rms_line(const std::string& out) {
  const auto at = out.find("RMS error:");
  return at == std::string::npos ? "" : out.substr(at, out.find('\n', at) - at);
}

// `run` with a calibration file, on an emulated IMU: the daemon starts, tracks, and the
// recording it writes names the file it applied. Returns the recording's metadata lines.
std::string run_daemon_with(const std::string& calibration, const testing::TempDir& dir) {
  std::string play = "t_s,gx,gy,gz,ax,ay,az\n";
  for (int k = 0; k < 200; ++k) play += std::to_string(k * 0.01) + ",0.1,0,0,0,0,9.81\n";
  dir.write("play.csv", play);
  const std::string link = dir.file("imu"), socket = dir.file("imu.sock"),
                    record = dir.file("recorded.csv");
  testing::ScopedProcess emulator(testing::start_imutrack(
      {"emulate", "--protocol", "mip", "--loop", "--from", dir.file("play.csv"), "--link", link}));
  testing::ScopedProcess daemon(testing::start_imutrack(
      {"run", "--device", link, "--protocol", "mip", "--listen", "unix:" + socket, "--record",
       record, "--calibration", calibration}));
  {
    daemon::ProtocolClient client("unix:" + socket, 0, 10.0);  // waits for the daemon to listen
    client.send("?WATCH={\"enable\":true};\n");
    EXPECT_TRUE(client.wait_for("ATT", 10.0)) << "no estimate from the daemon";
  }
  EXPECT_EQ(daemon.stop(), 0);
  emulator.stop();
  std::ifstream in(record);
  std::string line, metadata;
  while (std::getline(in, line) && line.starts_with("#")) metadata += line + "\n";
  return metadata;
}

TEST(CalibrationHandoff, ABiasFileIsTheBiasItHoldsInReplayAndRun) {
  testing::TempDir dir;
  const std::string cal = dir.file("bias.json");
  const auto fit =
      testing::run_imutrack("calibrate bias " + kTrial + ".csv.gz --window 0:24.5 -o " + cal);
  ASSERT_EQ(fit.exit_code, 0) << fit.err;
  const Calibration c = read_calibration_file(cal);
  ASSERT_TRUE(c.gyro);
  char bias[128];
  std::snprintf(bias, sizeof bias, "%.17g,%.17g,%.17g", c.gyro->bias.x(), c.gyro->bias.y(),
                c.gyro->bias.z());
  const auto with_file = testing::run_imutrack(scored("--mode gyro --calibration " + cal));
  const auto with_bias = testing::run_imutrack(scored("--mode gyro --bias " + std::string(bias)));
  const auto without = testing::run_imutrack(scored("--mode gyro"));
  ASSERT_EQ(with_file.exit_code, 0) << with_file.err;
  EXPECT_EQ(rms_line(with_file.out), rms_line(with_bias.out));
  EXPECT_NE(rms_line(with_file.out), rms_line(without.out));
  EXPECT_NE(run_daemon_with(cal, dir).find("# calibration: " + cal), std::string::npos);
}

TEST(CalibrationHandoff, AMultiPositionFileIsTakenByReplayAndRun) {
  testing::TempDir dir;
  testing::MultiPositionSession session;
  session.gyro_bias = Eigen::Vector3d(0.01, -0.02, 0.005);
  session.accel_bias = Eigen::Vector3d(0.1, -0.05, 0.2);
  session.gyro_noise = 1e-3;   // rad/s
  session.accel_noise = 0.01;  // m/s²
  const std::string log = dir.file("session.csv"), cal = dir.file("multipos.json");
  {
    SampleLogWriter w(log, {.accel = true});
    for (const ImuSample& s : session.samples()) w.write(s);
    w.close();
  }
  const auto fit = testing::run_imutrack("calibrate multipos " + log + " -o " + cal);
  ASSERT_EQ(fit.exit_code, 0) << fit.err;
  const auto replay = testing::run_imutrack("replay " + log + " --calibration " + cal);
  EXPECT_EQ(replay.exit_code, 0) << replay.err;
  EXPECT_NE(run_daemon_with(cal, dir).find("# calibration: " + cal), std::string::npos);
}

// A static sensor whose magnetometer sees the field through hard and soft iron: with the mag-only
// file `calibrate mag` wrote, replay's 9D heading is the undistorted one.
TEST(CalibrationHandoff, AMagOnlyFileCorrectsReplaysHeadingAndIsTakenByRun) {
  testing::TempDir dir;
  const Eigen::Matrix3d tilt =
      Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Matrix3d soft = tilt * Eigen::Vector3d(1.15, 0.9, 1.02).asDiagonal() *
                               tilt.transpose();  // symmetric, as soft iron is
  const Eigen::Vector3d hard(25, -14, 40);
  const auto raw = [&](const Eigen::Vector3d& field) { return soft * field + hard; };
  // The turns: the field in every direction of the sensor's frame, for the fit.
  const std::string turns = dir.file("turns.csv");
  {
    SampleLogWriter w(turns, {.accel = true, .mag = true});
    for (int k = 0; k < 2000; ++k) {
      const double polar = std::acos(1 - 2 * (k + 0.5) / 2000.0), azimuth = 2.39996 * k;
      ImuSample s;
      s.t_s = 0.01 * k;
      s.accel_m_s2 = Eigen::Vector3d(0, 0, 9.81);
      s.mag_uT = raw(48.0 * Eigen::Vector3d(std::sin(polar) * std::cos(azimuth),
                                            std::sin(polar) * std::sin(azimuth), std::cos(polar)));
      w.write(s);
    }
    w.close();
  }
  const std::string cal = dir.file("mag.json");
  const auto fit = testing::run_imutrack("calibrate mag " + turns + " -o " + cal);
  ASSERT_EQ(fit.exit_code, 0) << fit.err;
  const Calibration c = read_calibration_file(cal);
  ASSERT_TRUE(c.mag && !c.gyro && !c.accel);

  const Eigen::Vector3d field(0.0, 22.0, -42.0);  // north and down, µT
  const auto still_log = [&](const std::string& name, const Eigen::Vector3d& mag) {
    SampleLogWriter w(dir.file(name), {.accel = true, .mag = true});
    for (int k = 0; k < 3000; ++k) {
      ImuSample s;
      s.t_s = 0.01 * k;
      s.gyro_rad_s.setZero();
      s.accel_m_s2 = Eigen::Vector3d(0, 0, 9.81);
      s.mag_uT = mag;
      w.write(s);
    }
    w.close();
    return dir.file(name);
  };
  const auto last_q = [&](const std::string& args) {
    const auto r = testing::run_imutrack("replay " + args + " --format jsonl -o -");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    const auto last = r.out.rfind('{');
    const auto q = nlohmann::json::parse(r.out.substr(last))["q"];
    return Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
  };
  const Eigen::Quaterniond truth = last_q(still_log("true.csv", field));
  const std::string distorted = still_log("distorted.csv", raw(field));
  const double corrected = truth.angularDistance(last_q(distorted + " --calibration " + cal));
  const double uncorrected = truth.angularDistance(last_q(distorted));
  EXPECT_LT(corrected * 180 / M_PI, 1.0);
  EXPECT_GT(uncorrected * 180 / M_PI, 10.0);
  EXPECT_NE(run_daemon_with(cal, dir).find("# calibration: " + cal), std::string::npos);
}

// A file that corrects nothing (noise figures only) is refused by name, by replay and run alike.
TEST(CalibrationHandoff, AFileThatCorrectsNoSensorIsRefused) {
  testing::TempDir dir;
  Calibration noise_only;
  noise_only.noise["gyro_noise_density"] = 1e-4;
  const std::string cal = dir.file("noise.json");
  write_calibration_file(cal, noise_only);
  for (const std::string& command : std::vector<std::string>{
           "replay " + kTrial + ".csv.gz", "run --device /dev/imutrack-absent --protocol mip"}) {
    const auto r = testing::run_imutrack(command + " --calibration " + cal);
    EXPECT_EQ(r.exit_code, 2) << command;
    EXPECT_NE(r.err.find(cal + " has no gyro, accel or mag section"), std::string::npos) << r.err;
  }
}

}  // namespace
}  // namespace imutrack
