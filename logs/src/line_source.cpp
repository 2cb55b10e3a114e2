#include "imutrack/logs/line_source.hpp"

#include <zlib.h>

#include <unistd.h>
#include <cerrno>
#include <cstring>

#include "imutrack/logs/io_error.hpp"

namespace imutrack {

namespace {
constexpr std::size_t kBlockBytes = 1
                                    << 20;  // one read; large enough that zlib's overhead vanishes
}

struct LineSource::GzFile {
  gzFile handle = nullptr;
  ~GzFile() {
    if (handle) gzclose(handle);
  }
};

LineSource::LineSource(std::string path) : path_(std::move(path)), file_(new GzFile) {
  refuse_impossible_path(path_);
  errno = 0;
  // gzopen reads plain files unchanged, so one path serves both; "-" is standard input.
  file_->handle = path_ == "-" ? gzdopen(dup(STDIN_FILENO), "rb") : gzopen(path_.c_str(), "rb");
  if (!file_->handle) {
    throw IoError::in_file(
        path_, std::string("cannot open: ") + (errno ? std::strerror(errno) : "out of memory"));
  }
  gzbuffer(file_->handle, 256 * 1024);
  buffer_.resize(kBlockBytes);
}

LineSource::~LineSource() = default;

bool LineSource::refill() {
  if (eof_) return false;
  // Keep the unfinished line at the front, then append a block after it.
  const std::size_t pending = end_ - begin_;
  if (begin_ > 0 && pending > 0) std::memmove(buffer_.data(), buffer_.data() + begin_, pending);
  begin_ = 0;
  end_ = pending;
  if (buffer_.size() - end_ < kBlockBytes) buffer_.resize(end_ + kBlockBytes);
  const int got = gzread(file_->handle, buffer_.data() + end_, static_cast<unsigned>(kBlockBytes));
  if (got < 0) {
    int code = 0;
    const char* message = gzerror(file_->handle, &code);
    throw IoError::at_line(
        path_, line_number_ + 1,
        std::string("read failed: ") + (code == Z_ERRNO ? std::strerror(errno) : message));
  }
  if (got == 0) {
    eof_ = true;
    // A gzip stream cut short reads as a clean end without this check.
    int code = 0;
    const char* message = gzerror(file_->handle, &code);
    if (code != Z_OK && code != Z_STREAM_END) {
      throw IoError::at_line(path_, line_number_ + 1, std::string("read failed: ") + message);
    }
    return false;
  }
  end_ += static_cast<std::size_t>(got);
  return true;
}

bool LineSource::next(std::string_view& line) {
  std::size_t scanned = begin_;
  for (;;) {
    const void* nl = std::memchr(buffer_.data() + scanned, '\n', end_ - scanned);
    if (nl) {
      const auto pos = static_cast<std::size_t>(static_cast<const char*>(nl) - buffer_.data());
      std::size_t len = pos - begin_;
      if (len > 0 && buffer_[begin_ + len - 1] == '\r') --len;
      line = std::string_view(buffer_.data() + begin_, len);
      begin_ = pos + 1;
      ++line_number_;
      return true;
    }
    if (end_ - begin_ > kMaxLineBytes) {
      throw IoError::at_line(path_, line_number_ + 1, "line longer than 1 MiB: not a text log?");
    }
    const std::size_t pending = end_ - begin_;
    if (!refill()) {
      if (pending == 0) return false;
      unterminated_ = true;
      std::size_t len = end_ - begin_;
      if (len > 0 && buffer_[begin_ + len - 1] == '\r') --len;
      line = std::string_view(buffer_.data() + begin_, len);
      begin_ = end_;
      ++line_number_;
      return true;
    }
    scanned = begin_ + pending;
  }
}

}  // namespace imutrack
