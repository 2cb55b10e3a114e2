// What the daemon records: the decoded samples (a sample log, or with a path ending in .mcap an
// MCAP file of the readings and the estimates as ROS 2 messages, bags/mcap_estimate_writer.hpp)
// and the received bytes (a raw capture), each optional. An MCAP recording is complete (summary,
// footer) once the daemon stops or reopens it; until then each flush writes a chunk. Both are
// recordings in OutputFile's sense: rows reach the disk as they come (in whole rows), and an
// existing file is never opened, so neither a restart nor a SIGHUP without rotation loses a row:
// the new file takes the next free name (imu.csv, imu.1.csv, ...). Opening fails loudly at start
// (an unwritable path stops `imutrack run` with its reason); a failure at a later reopen is kept
// and reported by ?DEVICE, and recording resumes at the next.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "imutrack/bags/mcap_estimate_writer.hpp"
#include "imutrack/drivers/serial/raw_capture.hpp"
#include "imutrack/logs/output_file.hpp"
#include "imutrack/logs/sample_log_writer.hpp"
#include "imutrack/tracker/imu_sample.hpp"

namespace imutrack::daemon {

class Recorder {
 public:
  using Metadata = std::vector<std::pair<std::string, std::string>>;

  /// record_path / capture_path empty: that recording is off. Opens both now (the sample log's
  /// header waits for the first sample, which tells its columns). Throws IoError.
  Recorder(std::string record_path, std::string capture_path, Metadata metadata);

  /// Closes both and opens them again: at the same paths if logrotate moved the files away,
  /// else at the next free names. Throws IoError (and keeps it for report()).
  void reopen();

  void record_bytes(std::span<const std::uint8_t> bytes, double host_time_s) {
    if (capture_) capture_->write(bytes, host_time_s);
  }
  ~Recorder();

  /// Per sample: no allocation after the first.
  void record_sample(const ImuSample& s) {
    if (!samples_ && !mcap_ && pending_samples_file_) open_sample_log(s);
    if (samples_) samples_->write(s);
    if (mcap_) mcap_->write_reading(s);
    if (samples_ || mcap_) ++rows_;
  }
  /// The estimate of the sample recorded last (an MCAP recording holds both).
  void record_estimate(const Estimate& e) {
    if (mcap_ && !(e.status & kStatusRejected)) mcap_->write(e);
  }
  /// Hands what is buffered to the OS. Throws IoError.
  void flush();

  /// The "recording" object of ?DEVICE: the files being written (null: none), rows since start,
  /// the last error.
  nlohmann::ordered_json report() const;

 private:
  void open();
  void open_sample_log(const ImuSample& first);
  void close_mcap();

  std::string record_path_, capture_path_;
  Metadata metadata_;
  std::optional<OutputFile> pending_samples_file_;  ///< created, header not written yet
  std::string samples_file_path_;
  std::unique_ptr<SampleLogWriter> samples_;
  std::unique_ptr<bags::McapEstimateWriter> mcap_;
  std::unique_ptr<CaptureWriter> capture_;
  std::uint64_t rows_ = 0;
  std::string error_;
};

}  // namespace imutrack::daemon
