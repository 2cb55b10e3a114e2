#include "imutrack/bags/log_samples.hpp"

#include "imutrack/logs/option_error.hpp"

namespace imutrack::bags {

namespace {

void refuse_csv_options_for_topics(const std::string& path, const LogReading& reading,
                                   LogFormat format) {
  if (reading.columns) {
    throw OptionError("columns", path + " is a " + log_format_name(format) +
                                     ": its messages name their fields (a column layout is for "
                                     "a CSV)");
  }
}

}  // namespace

std::unique_ptr<SampleSource> open_log_samples(const std::string& path, const LogReading& reading) {
  const LogFormat format = sniff_log_format(path);
  if (format == LogFormat::csv) {
    return std::make_unique<SampleLogReader>(path, reading.columns, reading.time_order);
  }
  refuse_csv_options_for_topics(path, reading, format);
  return open_topic_samples(path, reading.topics);
}

SampleLog load_log_samples(const std::string& path, const LogReading& reading) {
  const LogFormat format = sniff_log_format(path);
  if (format == LogFormat::csv) return load_sample_log(path, reading.columns);
  refuse_csv_options_for_topics(path, reading, format);
  const auto source = open_topic_samples(path, reading.topics);
  SampleLog log;
  for (ImuSample s; source->next(s);) log.samples.push_back(s);
  log.columns_note = source->columns_note() + "; " + source->time_note();
  log.cut_last_row = source->cut_last_row();
  log.has_accel = !log.samples.empty() && log.samples.front().accel_m_s2.has_value();
  log.has_mag = source->topics().mag.has_value();
  return log;
}

}  // namespace imutrack::bags
