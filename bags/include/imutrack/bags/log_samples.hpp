// The samples of a log in any format imutrack reads: a sample log (CSV, plain or gzip, in its
// own layout or another program's) or a robotics log (ROS 1 bag, MCAP), told apart by the file's
// first bytes. Every command that takes a log opens it here.
#pragma once

#include <memory>
#include <string>

#include "imutrack/bags/topic_sample_source.hpp"
#include "imutrack/logs/column_layout.hpp"
#include "imutrack/logs/csv_table_reader.hpp"
#include "imutrack/logs/sample_log_reader.hpp"
#include "imutrack/logs/sample_source.hpp"

namespace imutrack::bags {

/// How to read a log: the layout and time rule a CSV is read by, the topics a bag's or MCAP's.
struct LogReading {
  const ColumnLayout* columns = nullptr;  ///< CSV only; nullptr: by the header's names
  TimeColumnOrder::Rule time_order = TimeColumnOrder::Rule::strictly_increasing;
  TopicSelection topics;  ///< bags and MCAP only
};

/// A source of the log's samples. Throws IoError (or OptionError for topics the file lacks, or
/// a column layout given for a bag).
std::unique_ptr<SampleSource> open_log_samples(const std::string& path,
                                               const LogReading& reading = {});

/// Every sample of a log and what its reader said of it, as load_sample_log does for a CSV.
SampleLog load_log_samples(const std::string& path, const LogReading& reading = {});

}  // namespace imutrack::bags
