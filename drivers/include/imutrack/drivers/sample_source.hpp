// Samples one at a time, from a sample log or from decoded bytes: what replay and the daemon read.
#pragma once

#include "imutrack/tracker/imu_sample.hpp"

namespace imutrack {

class SampleSource {
 public:
  virtual ~SampleSource() = default;
  /// The next sample; false at the end. Throws IoError on bad input.
  virtual bool next(ImuSample& sample) = 0;
};

}  // namespace imutrack
