#include "broad07_readings.hpp"

#include <string>

#include "imutrack/logs/sample_log_reader.hpp"

namespace imutrack::bench {

const std::vector<ImuSample>& broad07() {
  static const auto samples = read_sample_log(
      std::string(IMUTRACK_SOURCE_DIR) + "/recordings/broad/07_undisturbed_fast_rotation_B.csv.gz");
  return samples;
}

}  // namespace imutrack::bench
