#include "imutrack/bags/message_truth_source.hpp"

#include <cmath>

namespace imutrack::bags {

namespace {
// How far from unit length a quaternion may be and still be an orientation (the truth log's
// tolerance, truth_log_reader.hpp).
constexpr double kUnitTolerance = 1e-3;
}  // namespace

MessageTruthSource::MessageTruthSource(const std::string& path, const TopicSelection& selection)
    : samples_(open_topic_samples(path, selection)) {}

bool MessageTruthSource::next(TruthSample& sample) {
  ImuSample reading;
  if (!samples_->next(reading)) return false;
  const ImuMessage& m = samples_->last_imu_message();
  sample.t_s = reading.t_s;
  sample.valid = m.has_orientation && std::abs(m.orientation.norm() - 1.0) <= kUnitTolerance;
  sample.q = sample.valid ? m.orientation.normalized() : Eigen::Quaterniond::Identity();
  return true;
}

}  // namespace imutrack::bags
