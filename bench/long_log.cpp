// Writes a synthetic 9-axis sample log of any length to standard output, for measuring what a
// long log costs (`replay --offline`'s memory above all):
//   build/bench/long_log HOURS RATE_HZ |
//       /usr/bin/time -v build/apps/imutrack/imutrack replay - --offline -o /dev/null
// The sensor turns slowly about a wandering axis (5–9 °/s, never still), with a
// constant gyro bias and white noise on every axis, gravity and a 50 µT field with 60° dip: the
// readings a real IMU would give, so every pass of the smoother does its real work.
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include "imutrack/logs/csv_numbers.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: long_log HOURS RATE_HZ\n");
    return 2;
  }
  const double hours = std::atof(argv[1]), rate_hz = std::atof(argv[2]);
  if (!(hours > 0) || !(rate_hz > 0)) {
    std::fprintf(stderr, "long_log: HOURS and RATE_HZ must be above 0\n");
    return 2;
  }
  const auto samples = static_cast<long long>(hours * 3600 * rate_hz);
  const double dt = 1 / rate_hz;
  std::mt19937_64 random(20261217);
  std::normal_distribution<double> gyro_noise(0, 0.003), accel_noise(0, 0.02), mag_noise(0, 0.3);
  const Eigen::Vector3d bias(0.004, -0.002, 0.003);  // rad/s
  const Eigen::Vector3d gravity(0, 0, 9.81);         // m/s², the specific force at rest: up
  const double dip = 60 * M_PI / 180;
  const Eigen::Vector3d field(0, 50 * std::cos(dip), -50 * std::sin(dip));  // µT, north and down
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  std::string line;
  char number[32];
  std::fputs("t_s,gx,gy,gz,ax,ay,az,mx,my,mz\n", stdout);
  for (long long k = 0; k < samples; ++k) {
    const double t = static_cast<double>(k) * dt;
    // A body rate of 5–9 °/s about an axis that turns over minutes: above the 2 °/s under which a
    // steady rate reads as a rest (DriftCorrectionParams::rest_gyro_rad_s).
    const Eigen::Vector3d w =
        (7 + 2 * std::sin(t / 50)) * M_PI / 180 *
        Eigen::Vector3d(std::sin(t / 37), std::cos(t / 53), 0.5 * std::sin(t / 71)).normalized();
    q = (q * Eigen::Quaterniond(Eigen::AngleAxisd(w.norm() * dt, w.normalized()))).normalized();
    const Eigen::Matrix3d to_body = q.toRotationMatrix().transpose();
    const Eigen::Vector3d a = to_body * gravity, m = to_body * field;
    line.clear();
    const auto put = [&](double x) {
      line.append(number, imutrack::append_fixed(number, x, 6));
      line += ',';
    };
    put(t);
    for (int i = 0; i < 3; ++i) put(w[i] + bias[i] + gyro_noise(random));
    for (int i = 0; i < 3; ++i) put(a[i] + accel_noise(random));
    for (int i = 0; i < 3; ++i) put(m[i] + mag_noise(random));
    line.back() = '\n';
    std::fwrite(line.data(), 1, line.size(), stdout);
  }
  return 0;
}
