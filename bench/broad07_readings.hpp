// BROAD 07's real readings (fast rotation, accel and mag every sample, 286 Hz), read once, for the
// benchmarks that time a filter over a real recording: imutrack's tracker and the reference
// filters it is measured against run over the same samples in one process.
#pragma once

#include <vector>

#include "imutrack/tracker/imu_sample.hpp"

namespace imutrack::bench {

const std::vector<ImuSample>& broad07();

}  // namespace imutrack::bench
