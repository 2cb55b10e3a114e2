// A quarter turn about z at 1 rad/s, sampled at 100 Hz: the tracker alone, as another project
// would use it. Exits 0 when the orientation is the quarter turn to 1e-9 rad.
#include <cmath>
#include <cstdio>
#include <numbers>

#include "imutrack/tracker/s3.hpp"
#include "imutrack/tracker/tracker.hpp"

int main() {
  imutrack::TrackerParams params;
  params.mode = imutrack::TrackingMode::gyro;
  imutrack::Tracker tracker(params);
  const double seconds = std::numbers::pi / 2;
  const int n = static_cast<int>(std::round(seconds * 100));
  for (int k = 0; k <= n; ++k) {
    imutrack::ImuSample s;
    s.t_s = seconds * k / n;
    s.gyro_rad_s = Eigen::Vector3d(0, 0, 1.0);
    tracker.update(s);
  }
  const Eigen::Quaterniond expected = imutrack::s3::exp<double>(Eigen::Vector3d(0, 0, seconds));
  const double error_rad = imutrack::s3::rotation_angle(tracker.estimate().q, expected);
  std::printf("quarter turn: error %.3g rad\n", error_rad);
  return error_rad < 1e-9 ? 0 : 1;
}
