// The samples of a bag's or MCAP file's IMU topic, with its magnetometer topic's readings joined
// in: what replay, calibration and allan read from a robotics log.
//
// Times: the header stamps, in seconds from the first IMU stamp (kept in origin_ns, the
// recording's UTC start). When a topic's stamps are zero or go back in time, both topics use
// the recorder's receive times instead, and time_note() says so. Each magnetometer reading goes
// with the first IMU sample stamped at or after it; IMU samples before the first one are not
// handed out (a 9D filter starts from a sample with both), and the note counts them.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "imutrack/bags/imu_messages.hpp"
#include "imutrack/bags/pending_mag_readings.hpp"
#include "imutrack/bags/topic_log.hpp"
#include "imutrack/bags/topic_statistics.hpp"
#include "imutrack/logs/sample_source.hpp"

namespace imutrack::bags {

/// Which topics to read; each field named as the options it comes from say.
struct TopicSelection {
  std::string imu_topic;  ///< empty: the file's one Imu topic
  /// empty: the file's one MagneticField topic, if it has exactly one; "none": no magnetometer
  std::string mag_topic;
};

/// The topics a selection comes to in a file, and the clock their samples are read on.
struct ChosenTopics {
  TopicStatistics imu;
  std::optional<TopicStatistics> mag;
  bool by_receive_time = false;
  std::string receive_time_reason;  ///< which topic's stamps were unusable, and why
  std::int64_t origin_ns = 0;       ///< t = 0: the first IMU sample's time, ns since the epoch
};

/// Throws OptionError("imu_topic" / "mag_topic") for a topic the file does not have, one of
/// another type, or an Imu topic to find among none or several (the message lists them).
ChosenTopics choose_topics(const LogContents& contents, const TopicSelection& selection);

class TopicSampleSource final : public SampleSource {
 public:
  /// crcs: already_done when a first pass over the file (read_log_contents) checked them.
  TopicSampleSource(const std::string& path, ChosenTopics topics, CrcChecks crcs = CrcChecks::all);

  bool next(ImuSample& sample) override;
  std::string columns_note() const override;
  std::string time_note() const override;
  std::optional<std::int64_t> utc_start_ns() const override { return topics_.origin_ns; }

  const ChosenTopics& topics() const { return topics_; }
  /// The last IMU message's own orientation (valid when it had one): --truth-from-message.
  const ImuMessage& last_imu_message() const { return last_imu_; }

 private:
  bool read_imu(ImuMessage& imu);
  double seconds(std::int64_t ns) const;

  std::unique_ptr<TopicLog> log_;
  ChosenTopics topics_;
  std::uint32_t imu_index_ = UINT32_MAX, mag_index_ = UINT32_MAX;
  std::size_t topics_seen_ = 0;  ///< of log_->topics(), matched against the two above
  TopicMessage message_;
  ImuMessage pending_imu_, next_imu_, last_imu_;
  bool has_pending_ = false;
  MagneticFieldMessage next_mag_;
  PendingMagReadings mags_;
  bool mag_seen_ = false;
  std::uint64_t skipped_before_mag_ = 0;
};

/// The file's topics chosen by selection (one pass to count them), and a source of its samples.
std::unique_ptr<TopicSampleSource> open_topic_samples(const std::string& path,
                                                      const TopicSelection& selection);

}  // namespace imutrack::bags
