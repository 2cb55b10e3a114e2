// Raw captures: the bytes a device sent, chunk by chunk as they were received, each with its host
// receive time. An offline run over a capture goes through the very decoder a live run used, with
// the same timing.
//
// Format (version 1):
//   "IMUTRACK-CAPTURE 1\n"
//   "# key: value\n" ...            metadata (device, protocol, baud, start time), any number
//   "\n"                            end of the header
//   records, each: u64 LE host receive time in ns (monotonic clock) | u32 LE byte count n | n bytes
// The writer flushes whole records only, so a crash leaves at most a truncated last record, which
// the reader reports and ignores. n is at most 1 MiB.
#pragma once

#include <cstdint>
#include <cstdio>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "imutrack/drivers/serial/byte_source.hpp"
#include "imutrack/logs/output_file.hpp"

namespace imutrack {

inline constexpr const char* kCaptureMagic = "IMUTRACK-CAPTURE 1\n";
inline constexpr std::uint32_t kMaxCaptureRecordBytes = 1u << 20;

class CaptureWriter {
 public:
  /// Creates path -- a recording: if it exists, the first free numbered name (see OutputFile) --
  /// and writes the header. Throws IoError.
  CaptureWriter(std::string path, const std::vector<std::pair<std::string, std::string>>& metadata);
  CaptureWriter(OutputFile file, const std::vector<std::pair<std::string, std::string>>& metadata);
  /// Writes what is buffered (whole records); errors here are lost.
  ~CaptureWriter();
  CaptureWriter(const CaptureWriter&) = delete;
  CaptureWriter& operator=(const CaptureWriter&) = delete;

  /// Buffers one record (chunks larger than kMaxCaptureRecordBytes are split).
  void write(std::span<const std::uint8_t> bytes, double host_time_s);
  /// Writes buffered records to the file, in one write(2) of whole records. Throws IoError.
  void flush();
  const std::string& path() const { return file_.path(); }

 private:
  OutputFile file_;
  std::vector<std::uint8_t> buffer_;
};

/// True if the file starts with the capture magic.
bool is_raw_capture(const std::string& path);

/// Reads a raw capture, or a plain binary dump (any file without the magic: one chunk per 64 KiB
/// block, with no receive times, has_receive_times() false).
class FileByteSource final : public ByteSource {
 public:
  /// Throws IoError naming the file if it cannot be opened or its header is malformed.
  explicit FileByteSource(std::string path);
  ~FileByteSource() override;

  /// Returns the next record (or block); gone at the end of the file. timeout_s is ignored.
  ReadResult read(std::span<std::uint8_t> buffer, double timeout_s) override;
  int poll_fd() const override { return -1; }
  std::string describe() const override;

  bool has_receive_times() const { return capture_; }
  const std::vector<std::pair<std::string, std::string>>& metadata() const { return metadata_; }
  /// The line's baud rate, from the capture's `# baud:` line; 0 without one (a plain dump).
  double baud() const { return baud_; }
  /// baud(), unless the capture says `# bytes_paced: no` (its port was a USB CDC-ACM device).
  double line_rate_baud() const override { return paced_ ? baud_ : 0.0; }
  /// Bytes of a last record cut short (a crash while recording), ignored.
  std::uint64_t truncated_tail_bytes() const { return truncated_tail_bytes_; }

 private:
  void read_header();
  double parse_baud(const std::string& value, std::size_t line) const;
  bool parse_paced(const std::string& value, std::size_t line) const;

  std::string path_;
  std::FILE* file_ = nullptr;
  bool capture_ = false;
  double baud_ = 0.0;
  bool paced_ = true;
  std::vector<std::pair<std::string, std::string>> metadata_;
  std::vector<std::uint8_t> record_;  ///< the current record
  std::size_t record_pos_ = 0;        ///< bytes of it already returned
  double record_time_s_ = 0.0;
  std::uint64_t truncated_tail_bytes_ = 0;
};

}  // namespace imutrack
