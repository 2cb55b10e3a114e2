// The samples of a bag's or MCAP file's IMU topic, with its magnetometer topic's readings joined
// in: what replay, calibration and allan read from a robotics log.
//
// Times: the header stamps, in seconds from the first IMU message's (kept as utc_start_ns, the
// recording's UTC start), or the recorder's receive times from the first stamp that is zero or
// goes back in time (TopicClock); time_note() says which. Each magnetometer reading goes with
// the first IMU sample timed at or after it; IMU samples before the first one are not handed out
// (a 9D filter starts from a sample with both), and the note counts them.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "imutrack/bags/imu_messages.hpp"
#include "imutrack/bags/pending_mag_readings.hpp"
#include "imutrack/bags/topic_clock.hpp"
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

/// The topics a selection comes to in a file.
struct ChosenTopics {
  TopicStatistics imu;
  std::optional<TopicStatistics> mag;
};

/// Throws OptionError("imu_topic" / "mag_topic") for a topic the file does not have, one of
/// another type, or an Imu topic to find among none or several (the message lists them).
ChosenTopics choose_topics(const LogContents& contents, const TopicSelection& selection);

class TopicSampleSource final : public SampleSource {
 public:
  /// crcs: already_done when a first pass over the file (read_log_contents) checked them.
  /// Reads up to the first IMU message, which is t = 0. Throws IoError as the readers do, and
  /// OptionError("imu_topic") when the topic has no message.
  TopicSampleSource(const std::string& path, ChosenTopics topics, CrcChecks crcs = CrcChecks::all);

  bool next(ImuSample& sample) override;
  std::string columns_note() const override;
  std::string time_note() const override;
  /// Where a file its writer never closed ends (TopicLog::cut_short), once read to the end.
  std::string cut_last_row() const override { return log_->cut_short(); }
  std::optional<std::int64_t> utc_start_ns() const override { return origin_ns_; }

  const ChosenTopics& topics() const { return topics_; }
  /// Whether the samples so far were timed by the receive times.
  bool on_receive_times() const { return clock_.on_receive_times(); }
  /// The last IMU message's own orientation (valid when it had one): --truth-from-message.
  const ImuMessage& last_imu_message() const { return last_imu_; }

 private:
  /// The next IMU message, timed; by_receive: whether by its receive time.
  bool read_imu(ImuMessage& imu, bool& by_receive);
  double seconds(std::int64_t ns) const;

  std::unique_ptr<TopicLog> log_;
  ChosenTopics topics_;
  std::uint32_t imu_index_ = UINT32_MAX, mag_index_ = UINT32_MAX;
  std::size_t topics_seen_ = 0;  ///< of log_->topics(), matched against the two above
  TopicMessage message_;
  ImuMessage pending_imu_, next_imu_, last_imu_;
  bool has_pending_ = false, pending_by_receive_ = false, next_by_receive_ = false;
  TopicClock clock_;
  std::optional<std::int64_t> origin_ns_;  ///< the first IMU message's time
  MagneticFieldMessage next_mag_;
  PendingMagReadings mags_;
  bool mag_seen_ = false;
  std::uint64_t skipped_before_mag_ = 0;
};

/// The file's topics chosen by selection, and a source of its samples. The topics come from the
/// file's index when it has one (read_log_index: then the file is read once, its CRCs checked as
/// the samples are read), else from a first pass over its messages.
std::unique_ptr<TopicSampleSource> open_topic_samples(const std::string& path,
                                                      const TopicSelection& selection);

}  // namespace imutrack::bags
