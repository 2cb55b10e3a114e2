#include "imutrack/drivers/serial/raw_capture.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "imutrack/drivers/protocols/little_endian.hpp"
#include "imutrack/logs/io_error.hpp"

namespace imutrack {

namespace {
constexpr std::size_t kRecordHeaderBytes = 12;
constexpr std::size_t kDumpBlockBytes = 64 * 1024;
constexpr std::size_t kFlushBytes = 256 * 1024;
}  // namespace

CaptureWriter::CaptureWriter(std::string path,
                             const std::vector<std::pair<std::string, std::string>>& metadata)
    : CaptureWriter(OutputFile(std::move(path), OutputMode::new_file), metadata) {}

CaptureWriter::CaptureWriter(OutputFile file,
                             const std::vector<std::pair<std::string, std::string>>& metadata)
    : file_(std::move(file)) {
  std::string header = kCaptureMagic;
  for (const auto& [key, value] : metadata) header += "# " + key + ": " + value + "\n";
  header += "\n";
  buffer_.assign(header.begin(), header.end());
  flush();
}

CaptureWriter::~CaptureWriter() {
  try {
    flush();
  } catch (const IoError&) {
    // Nothing to tell from a destructor.
  }
}

void CaptureWriter::write(std::span<const std::uint8_t> bytes, double host_time_s) {
  while (!bytes.empty()) {
    const std::size_t n = std::min<std::size_t>(bytes.size(), kMaxCaptureRecordBytes);
    std::uint8_t header[kRecordHeaderBytes];
    wire::put_u64_le(header,
                     static_cast<std::uint64_t>(std::llround(std::max(0.0, host_time_s) * 1e9)));
    wire::put_u32_le(header + 8, static_cast<std::uint32_t>(n));
    buffer_.insert(buffer_.end(), header, header + kRecordHeaderBytes);
    buffer_.insert(buffer_.end(), bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(n));
    bytes = bytes.subspan(n);
  }
  if (buffer_.size() >= kFlushBytes) flush();
}

void CaptureWriter::flush() {
  if (buffer_.empty()) return;
  file_.write_all(std::string_view(reinterpret_cast<const char*>(buffer_.data()), buffer_.size()));
  buffer_.clear();
}

bool is_raw_capture(const std::string& path) {
  refuse_impossible_path(path);
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return false;
  char magic[32] = {};
  const std::size_t n = std::fread(magic, 1, std::strlen(kCaptureMagic), f);
  std::fclose(f);
  return n == std::strlen(kCaptureMagic) && std::memcmp(magic, kCaptureMagic, n) == 0;
}

FileByteSource::FileByteSource(std::string path) : path_(std::move(path)) {
  capture_ = is_raw_capture(path_);
  refuse_impossible_path(path_);
  file_ = std::fopen(path_.c_str(), "rb");
  if (!file_) throw IoError::in_file(path_, std::string("cannot open: ") + std::strerror(errno));
  if (!capture_) return;
  try {
    read_header();
  } catch (...) {
    std::fclose(file_);  // a constructor that throws runs no destructor
    throw;
  }
}

void FileByteSource::read_header() {
  // Header: the magic line, metadata lines, an empty line.
  char line[4096];
  std::size_t number = 0;
  while (std::fgets(line, sizeof line, file_)) {
    ++number;
    std::string s(line);
    if (s.empty() || s.back() != '\n') {
      throw IoError::at_line(path_, number, "capture header line too long or cut short");
    }
    s.pop_back();
    if (number == 1) continue;  // the magic
    if (s.empty()) return;
    const std::size_t colon = s.find(':');
    if (s.rfind("# ", 0) != 0 || colon == std::string::npos) {
      throw IoError::at_line(path_, number,
                             "expected a \"# key: value\" header line or an empty "
                             "line, got " +
                                 quote_field(s));
    }
    std::size_t v = colon + 1;
    while (v < s.size() && s[v] == ' ') ++v;
    metadata_.emplace_back(s.substr(2, colon - 2), s.substr(v));
    const auto& [key, value] = metadata_.back();
    if (key == "baud") baud_ = parse_baud(value, number);
    if (key == "bytes_paced") paced_ = parse_paced(value, number);
  }
  throw IoError::in_file(path_, "capture header has no end (an empty line)");
}

double FileByteSource::parse_baud(const std::string& value, std::size_t line) const {
  char* end = nullptr;
  errno = 0;
  const long baud = std::strtol(value.c_str(), &end, 10);
  if (value.empty() || *end != '\0' || errno != 0 || baud <= 0) {
    throw IoError::at_line(
        path_, line, "baud: expected a whole number of bits/s above 0, got " + quote_field(value));
  }
  return static_cast<double>(baud);
}

bool FileByteSource::parse_paced(const std::string& value, std::size_t line) const {
  if (value != "yes" && value != "no") {
    throw IoError::at_line(path_, line,
                           "bytes_paced: expected yes or no, got " + quote_field(value));
  }
  return value == "yes";
}

FileByteSource::~FileByteSource() {
  if (file_) std::fclose(file_);
}

std::string FileByteSource::describe() const {
  return path_ + (capture_ ? " (raw capture)" : " (plain binary dump)");
}

ReadResult FileByteSource::read(std::span<std::uint8_t> buffer, double) {
  ReadResult r;
  while (record_pos_ == record_.size()) {  // (empty records are skipped)
    record_pos_ = 0;
    if (capture_) {
      std::uint8_t header[kRecordHeaderBytes];
      const std::size_t got = std::fread(header, 1, kRecordHeaderBytes, file_);
      if (got < kRecordHeaderBytes) {
        truncated_tail_bytes_ += got;
        record_.clear();
        r.status = ReadResult::gone;
        return r;
      }
      const std::uint32_t n = wire::u32_le(header + 8);
      if (n > kMaxCaptureRecordBytes) {
        r.status = ReadResult::error;
        r.message = path_ + ": record of " + std::to_string(n) +
                    " bytes, over the 1 MiB limit: " + "not a capture, or a corrupted one";
        return r;
      }
      record_.resize(n);
      const std::size_t body = std::fread(record_.data(), 1, n, file_);
      if (body < n) {
        truncated_tail_bytes_ += kRecordHeaderBytes + body;
        record_.clear();
        r.status = ReadResult::gone;
        return r;
      }
      record_time_s_ = static_cast<double>(wire::u64_le(header)) * 1e-9;
    } else {
      record_.resize(kDumpBlockBytes);
      record_.resize(std::fread(record_.data(), 1, kDumpBlockBytes, file_));
      record_time_s_ = 0.0;
    }
    if (record_.empty() && !capture_) {
      r.status = std::ferror(file_) ? ReadResult::error : ReadResult::gone;
      if (r.status == ReadResult::error) r.message = path_ + ": " + std::strerror(errno);
      return r;
    }
  }
  const std::size_t n = std::min(buffer.size(), record_.size() - record_pos_);
  std::memcpy(buffer.data(), record_.data() + record_pos_, n);
  record_pos_ += n;
  r.status = ReadResult::data;
  r.bytes = n;
  r.host_time_s = record_time_s_;
  return r;
}

}  // namespace imutrack
