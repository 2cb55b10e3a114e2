// The orientation a device logged in its own IMU messages, as the truth a replay is scored
// against (replay --truth-from-message): many IMUs publish their own estimate in
// sensor_msgs/Imu's orientation field. A message without one (REP 145: covariance[0] = -1, or a
// zero or non-unit quaternion) is a row without truth. Its times are the samples' (the same
// topics, the same clock).
#pragma once

#include <memory>
#include <string>

#include "imutrack/bags/topic_sample_source.hpp"
#include "imutrack/logs/truth_log_reader.hpp"

namespace imutrack::bags {

class MessageTruthSource final : public TruthSource {
 public:
  /// The file's topics as selection says; throws IoError or OptionError as open_topic_samples.
  MessageTruthSource(const std::string& path, const TopicSelection& selection);
  bool next(TruthSample& sample) override;

 private:
  std::unique_ptr<TopicSampleSource> samples_;
};

}  // namespace imutrack::bags
