// Samples one at a time, from a sample log or from decoded bytes: what replay and the daemon read.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "imutrack/tracker/imu_sample.hpp"

namespace imutrack {

class SampleSource {
 public:
  virtual ~SampleSource() = default;
  /// The next sample; false at the end. Throws IoError on bad input.
  virtual bool next(ImuSample& sample) = 0;
  /// After the end: a one-line diagnostic if the input ended in a cut row that was not read
  /// (see CsvTableReader::cut_last_row); empty otherwise.
  virtual std::string cut_last_row() const { return {}; }
  /// How the input's columns were read when not by their standard names (see SampleLogReader);
  /// empty otherwise.
  virtual std::string columns_note() const { return {}; }
  /// After the end: how the input's time column was re-timed (RetimedSampleSource); empty when
  /// its times were used as they are.
  virtual std::string time_note() const { return {}; }
  /// The recording's t = 0 as ns since 1970 (UTC), when the input says: a sample log's
  /// `# start:` metadata, a bag's first stamp. Known before the first sample.
  virtual std::optional<std::int64_t> utc_start_ns() const { return std::nullopt; }
};

}  // namespace imutrack
