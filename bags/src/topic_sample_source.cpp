#include "imutrack/bags/topic_sample_source.hpp"

#include "imutrack/bags/byte_cursor.hpp"
#include "imutrack/bags/log_index.hpp"
#include "imutrack/logs/io_error.hpp"
#include "imutrack/logs/option_error.hpp"
#include "imutrack/logs/utc_time.hpp"

namespace imutrack::bags {

namespace {

constexpr double kMicroteslaPerTesla = 1e6;

std::string listing(const LogContents& contents, ImuMessageType kind) {
  std::string list;
  for (const TopicStatistics& t : contents.topics) {
    if (t.kind != kind) continue;
    list += (list.empty() ? "" : ", ") + shown(t.info.name);
  }
  return list.empty() ? "none" : list;
}

const TopicStatistics& named_topic(const LogContents& contents, const std::string& name,
                                   ImuMessageType kind, const char* field, const char* type) {
  for (const TopicStatistics& t : contents.topics) {
    if (t.info.name != name) continue;
    if (t.kind != kind) {
      throw OptionError(field, shown(name) + " in " + contents.path + " is " + shown(t.info.type) +
                                   " (" + shown(t.info.encoding_name) + "), not " + type);
    }
    return t;
  }
  throw OptionError(field, "no topic " + shown(name) + " in " + contents.path + " (its " + type +
                               " topics: " + listing(contents, kind) + ")");
}

// The one topic of a kind, if there is exactly one.
const TopicStatistics* only_topic(const LogContents& contents, ImuMessageType kind) {
  const TopicStatistics* found = nullptr;
  for (const TopicStatistics& t : contents.topics) {
    if (t.kind != kind) continue;
    if (found) return nullptr;
    found = &t;
  }
  return found;
}

}  // namespace

ChosenTopics choose_topics(const LogContents& contents, const TopicSelection& selection) {
  ChosenTopics chosen;
  if (!selection.imu_topic.empty()) {
    chosen.imu = named_topic(contents, selection.imu_topic, ImuMessageType::imu, "imu_topic",
                             "sensor_msgs/Imu");
  } else if (const TopicStatistics* only = only_topic(contents, ImuMessageType::imu)) {
    chosen.imu = *only;
  } else {
    throw OptionError("imu_topic",
                      contents.path + " has " +
                          (listing(contents, ImuMessageType::imu) == "none"
                               ? "no sensor_msgs/Imu topic"
                               : "several sensor_msgs/Imu topics (" +
                                     listing(contents, ImuMessageType::imu) + "): name one"));
  }
  if (selection.mag_topic == "none") {
  } else if (!selection.mag_topic.empty()) {
    chosen.mag = named_topic(contents, selection.mag_topic, ImuMessageType::magnetic_field,
                             "mag_topic", "sensor_msgs/MagneticField");
  } else if (const TopicStatistics* only = only_topic(contents, ImuMessageType::magnetic_field)) {
    if (only->count > 0 || !contents.counted) chosen.mag = *only;
  }
  return chosen;
}

TopicSampleSource::TopicSampleSource(const std::string& path, ChosenTopics topics, CrcChecks crcs)
    : log_(open_topic_log(path, crcs)), topics_(std::move(topics)) {
  has_pending_ = read_imu(pending_imu_, pending_by_receive_);
  if (!has_pending_) {
    throw OptionError("imu_topic",
                      shown(topics_.imu.info.name) + " in " + path + " has no message");
  }
}

double TopicSampleSource::seconds(std::int64_t ns) const {
  // In integer ns first: a double of ns since 1970 keeps only a quarter of a microsecond.
  return static_cast<double>(ns - origin_ns_.value_or(0)) / 1e9;
}

// The next IMU message, taking in the magnetometer messages before it.
bool TopicSampleSource::read_imu(ImuMessage& imu, bool& by_receive) {
  while (log_->next(message_)) {
    // A topic is named once (TopicLog::topic_index): look at each new one only.
    for (; topics_seen_ < log_->topics().size(); ++topics_seen_) {
      const TopicInfo& info = log_->topics()[topics_seen_];
      const auto index = static_cast<std::uint32_t>(topics_seen_);
      if (info.name == topics_.imu.info.name && info.type == topics_.imu.info.type) {
        imu_index_ = index;
      } else if (topics_.mag && info.name == topics_.mag->info.name &&
                 info.type == topics_.mag->info.type) {
        mag_index_ = index;
      }
    }
    try {
      if (message_.topic == imu_index_) {
        decode_imu(message_.data, topics_.imu.info.encoding, imu);
        imu.stamp.ns = clock_.time_ns(TopicClock::imu, imu.stamp, message_.receive_time_ns);
        by_receive = clock_.on_receive_times();
        if (!origin_ns_) origin_ns_ = imu.stamp.ns;
        return true;
      }
      if (message_.topic == mag_index_) {
        decode_magnetic_field(message_.data, topics_.mag->info.encoding, next_mag_);
        next_mag_.stamp.ns =
            clock_.time_ns(TopicClock::magnetometer, next_mag_.stamp, message_.receive_time_ns);
        mags_.push(next_mag_);
      }
    } catch (const CutRecord& e) {
      throw IoError(log_->where(message_) + ": " + shown(log_->topics()[message_.topic].name) +
                    ": " + e.what());
    }
  }
  return false;
}

bool TopicSampleSource::next(ImuSample& sample) {
  while (has_pending_) {
    // The messages up to the next IMU one: every magnetometer reading stamped at or before this
    // IMU sample has come by then, however the recorder interleaved the topics.
    const bool more = read_imu(next_imu_, next_by_receive_);
    const std::optional<MagneticFieldMessage> mag = mags_.take_latest_until(pending_imu_.stamp.ns);
    if (mag) mag_seen_ = true;
    const ImuMessage imu = pending_imu_;
    const bool by_receive = pending_by_receive_;
    pending_imu_ = next_imu_;
    pending_by_receive_ = next_by_receive_;
    has_pending_ = more;
    if (topics_.mag && !mag_seen_) {
      ++skipped_before_mag_;
      continue;
    }
    last_imu_ = imu;
    sample.t_s = seconds(imu.stamp.ns);
    sample.gyro_rad_s = imu.angular_velocity_rad_s;
    sample.accel_m_s2.reset();
    if (imu.has_linear_acceleration) sample.accel_m_s2 = imu.linear_acceleration_m_s2;
    sample.mag_uT.reset();
    if (mag) sample.mag_uT = mag->field_T * kMicroteslaPerTesla;
    sample.time_source = by_receive ? TimeSource::host : TimeSource::device;
    return true;
  }
  return false;
}

std::string TopicSampleSource::columns_note() const {
  std::string note = "topic " + topics_.imu.info.name + " (" + topics_.imu.info.type + ")";
  if (topics_.mag) note += ", magnetometer " + topics_.mag->info.name;
  return note;
}

std::string TopicSampleSource::time_note() const {
  std::string note =
      "t_s: " + clock_.describe({topics_.imu.info.name, topics_.mag ? topics_.mag->info.name : ""});
  if (origin_ns_) note += ", t = 0 at " + utc_iso8601_ns(*origin_ns_);
  if (skipped_before_mag_ > 0) {
    note += "; " + std::to_string(skipped_before_mag_) +
            " IMU samples before the first magnetometer reading left out";
  }
  return note;
}

std::unique_ptr<TopicSampleSource> open_topic_samples(const std::string& path,
                                                      const TopicSelection& selection) {
  if (std::optional<LogContents> index = read_log_index(path)) {
    return std::make_unique<TopicSampleSource>(path, choose_topics(*index, selection));
  }
  // The first pass (read_log_contents) checks the file's CRCs; this one need not again.
  return std::make_unique<TopicSampleSource>(
      path, choose_topics(read_log_contents(path), selection), CrcChecks::already_done);
}

}  // namespace imutrack::bags
