#include "imutrack/drivers/csv_file_writer.hpp"

#include <cerrno>
#include <cstring>

#include "imutrack/drivers/io_error.hpp"

namespace imutrack {

CsvFileWriter::CsvFileWriter(std::string path) : path_(std::move(path)), buffer_(kBufferBytes) {
  if (path_ == "-") {
    file_ = stdout;
    return;
  }
  file_ = std::fopen(path_.c_str(), "wb");
  if (!file_) throw IoError::in_file(path_, std::string("cannot write: ") + std::strerror(errno));
  owns_file_ = true;
}

CsvFileWriter::~CsvFileWriter() {
  if (!file_) return;
  if (used_ > 0) std::fwrite(buffer_.data(), 1, used_, file_);
  if (owns_file_) {
    std::fclose(file_);
  } else {
    std::fflush(file_);
  }
}

void CsvFileWriter::drain() {
  if (used_ == 0) return;
  if (std::fwrite(buffer_.data(), 1, used_, file_) != used_) {
    throw IoError::in_file(path_, std::string("write failed: ") + std::strerror(errno));
  }
  used_ = 0;
}

char* CsvFileWriter::begin_line(std::size_t max_bytes) {
  if (buffer_.size() - used_ < max_bytes + 1) {
    drain();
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
  drain();
  if (std::fflush(file_) != 0) {
    throw IoError::in_file(path_, std::string("write failed: ") + std::strerror(errno));
  }
}

void CsvFileWriter::close() {
  flush();
  if (owns_file_) {
    std::FILE* f = file_;
    file_ = nullptr;
    if (std::fclose(f) != 0) {
      throw IoError::in_file(path_, std::string("close failed: ") + std::strerror(errno));
    }
  }
}

}  // namespace imutrack
