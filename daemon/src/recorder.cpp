#include "imutrack/daemon/recorder.hpp"

#include <chrono>
#include <cmath>

#include "imutrack/logs/io_error.hpp"
#include "imutrack/logs/utc_time.hpp"

namespace imutrack::daemon {

Recorder::Recorder(std::string record_path, std::string capture_path, Metadata metadata)
    : record_path_(std::move(record_path)),
      capture_path_(std::move(capture_path)),
      metadata_(std::move(metadata)) {
  open();
}

void Recorder::open() {
  Metadata metadata = metadata_;
  metadata.emplace_back("start", utc_now_iso8601());
  if (!capture_path_.empty()) {
    capture_ =
        std::make_unique<CaptureWriter>(OutputFile(capture_path_, OutputMode::new_file), metadata);
  }
  if (!record_path_.empty()) {
    pending_samples_file_.emplace(record_path_, OutputMode::new_file);
    samples_file_path_ = pending_samples_file_->path();
  }
}

Recorder::~Recorder() {
  try {
    close_mcap();
  } catch (const IoError&) {
    // A recording that cannot be completed keeps what reached the disk.
  }
}

void Recorder::close_mcap() {
  if (mcap_) mcap_->close();
  mcap_.reset();
}

void Recorder::open_sample_log(const ImuSample& first) {
  if (record_path_.ends_with(".mcap")) {
    // Absolute times: this sample is now, and t = 0 is its time before it.
    const std::int64_t now_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                    std::chrono::system_clock::now().time_since_epoch())
                                    .count();
    mcap_ = std::make_unique<bags::McapEstimateWriter>(std::move(*pending_samples_file_),
                                                       now_ns - std::llround(first.t_s * 1e9),
                                                       bags::McapEstimateWriter::Readings::written);
    pending_samples_file_.reset();
    return;
  }
  Metadata metadata = metadata_;
  metadata.emplace_back("start", utc_now_iso8601());
  samples_ = std::make_unique<SampleLogWriter>(
      std::move(*pending_samples_file_),
      SampleLogLayout{first.accel_m_s2.has_value(), first.mag_uT.has_value()}, metadata);
  pending_samples_file_.reset();
}

void Recorder::reopen() {
  // Whatever happens next, what was recorded so far is on disk and closed.
  std::string failure;
  try {
    flush();
  } catch (const IoError& e) {
    failure = e.what();
  }
  samples_.reset();
  try {
    close_mcap();
  } catch (const IoError& e) {
    failure = e.what();
  }
  capture_.reset();
  pending_samples_file_.reset();
  samples_file_path_.clear();
  try {
    open();
  } catch (const IoError& e) {
    failure = e.what();
  }
  error_ = failure;
  if (!failure.empty()) throw IoError(failure);
}

void Recorder::flush() {
  try {
    if (samples_) samples_->flush();
    if (mcap_) mcap_->flush();
    if (capture_) capture_->flush();
  } catch (const IoError& e) {
    error_ = e.what();
    throw;
  }
}

nlohmann::ordered_json Recorder::report() const {
  const auto path_or_null = [](const std::string& p) {
    return p.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(p);
  };
  nlohmann::ordered_json r{{"record", path_or_null(samples_file_path_)},
                           {"capture", path_or_null(capture_ ? capture_->path() : std::string())},
                           {"rows", rows_}};
  if (!error_.empty()) r["error"] = error_;
  return r;
}

}  // namespace imutrack::daemon
