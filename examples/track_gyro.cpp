// The tracker in a dozen lines: construct it, feed it samples, read the estimate. A sensor turning
// at 0.5 rad/s about z for 2 s, sampled at 100 Hz, ends up turned by 1 rad (57.3°).
#include <cstdio>

#include "imutrack/tracker/s3.hpp"
#include "imutrack/tracker/tracker.hpp"

int main() {
  imutrack::TrackerParams params;
  params.mode = imutrack::TrackingMode::gyro;  // no accelerometer or magnetometer here
  imutrack::Tracker tracker(params);
  for (int k = 0; k <= 200; ++k) {
    imutrack::ImuSample sample;
    sample.t_s = 0.01 * k;                               // seconds, from the sensor
    sample.gyro_rad_s = Eigen::Vector3d(0.0, 0.0, 0.5);  // body-frame rate, rad/s
    tracker.update(sample);
  }
  const imutrack::Estimate& e = tracker.estimate();
  std::printf("q = (%.6f, %.6f, %.6f, %.6f), turned by %.3f deg\n", e.q.w(), e.q.x(), e.q.y(),
              e.q.z(), imutrack::s3::rotation_angle(e.q) * 57.29577951308232);
  return 0;
}
