#include "imutrack/logs/csv_file_writer.hpp"

#include <cstring>

#include "imutrack/logs/io_error.hpp"

namespace imutrack {

CsvFileWriter::CsvFileWriter(std::string path, OutputMode mode)
    : CsvFileWriter(OutputFile(std::move(path), mode)) {}

CsvFileWriter::CsvFileWriter(OutputFile file)
    : file_(std::move(file)), keep_on_destruction_(file_.writes_through()), buffer_(kBufferBytes) {}

CsvFileWriter::~CsvFileWriter() {
  // A temporary output is worth nothing until close() has renamed it; a recording or standard
  // output is written through, and what is buffered at the end is its.
  if (closed_ || !keep_on_destruction_) return;
  try {
    flush();
  } catch (const IoError&) {
    // Nothing to tell from a destructor; close() reports.
  }
}

char* CsvFileWriter::begin_line(std::size_t max_bytes) {
  if (buffer_.size() - used_ < max_bytes + 1) {
    flush();
    if (buffer_.size() < max_bytes + 1) buffer_.resize(max_bytes + 1);
  }
  return buffer_.data() + used_;
}

void CsvFileWriter::commit_line(char* end) {
  *end++ = '\n';
  used_ = static_cast<std::size_t>(end - buffer_.data());
}

void CsvFileWriter::write_line(std::string_view line) {
  char* p = begin_line(line.size());
  std::memcpy(p, line.data(), line.size());
  commit_line(p + line.size());
}

void CsvFileWriter::flush() {
  if (used_ == 0) return;
  file_.write_all(std::string_view(buffer_.data(), used_));
  used_ = 0;
}

void CsvFileWriter::close() {
  flush();
  closed_ = true;
  file_.commit();
}

}  // namespace imutrack
