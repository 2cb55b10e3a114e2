#include "imutrack/logs/line_source.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "imutrack/logs/io_error.hpp"

namespace imutrack {

namespace {

constexpr std::size_t kBlockBytes = 1
                                    << 20;  // one read; large enough that zlib's overhead vanishes
constexpr int kGzipOnly = 15 + 16;          // inflateInit2: a gzip header and trailer

}  // namespace

// The file's bytes, inflated when it is gzip: read with read(2) and zlib's inflate rather than
// gzread, which takes bytes after the last gzip member that are not gzip for the end of the file
// (a damaged or appended .gz replayed with exit 0 and its rows after the damage lost).
struct LineSource::GzFile {
  int fd = -1;
  bool owns_fd = true;
  bool started = false;  ///< the first bytes have told plain from gzip
  bool gzip = false;
  bool ended = false;           ///< nothing more to give
  bool junk_after_end = false;  ///< bytes followed the gzip data that were not gzip
  z_stream z{};
  bool inflating = false;
  std::vector<unsigned char> raw = std::vector<unsigned char>(256 * 1024);
  std::size_t raw_begin = 0, raw_end = 0;
  bool raw_eof = false;

  ~GzFile() {
    if (inflating) inflateEnd(&z);
    if (owns_fd && fd >= 0) ::close(fd);
  }
  std::size_t raw_available() const { return raw_end - raw_begin; }
  /// Reads more of the file into `raw` (after what is unused); false at its end.
  bool read_raw(const std::string& path);
  /// Up to n bytes of the content into out; 0 at its end. Throws IoError.
  std::size_t read(char* out, std::size_t n, const std::string& path);
  std::size_t inflate_into(char* out, std::size_t n, const std::string& path);
  /// After a gzip member: another member, or the end; anything else is refused.
  void next_member(const std::string& path);
};

bool LineSource::GzFile::read_raw(const std::string& path) {
  if (raw_eof) return false;
  if (raw_begin > 0) {
    std::memmove(raw.data(), raw.data() + raw_begin, raw_available());
    raw_end -= raw_begin;
    raw_begin = 0;
  }
  for (;;) {
    const ssize_t n = ::read(fd, raw.data() + raw_end, raw.size() - raw_end);
    if (n > 0) {
      raw_end += static_cast<std::size_t>(n);
      return true;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw IoError::in_file(path, std::string("read failed: ") + std::strerror(errno));
    raw_eof = true;
    return false;
  }
}

std::size_t LineSource::GzFile::read(char* out, std::size_t n, const std::string& path) {
  if (!started) {
    while (raw_available() < 2 && read_raw(path)) {
    }
    started = true;
    gzip = raw_available() >= 2 && raw[raw_begin] == 0x1f && raw[raw_begin + 1] == 0x8b;
    if (gzip && inflateInit2(&z, kGzipOnly) != Z_OK) throw IoError::in_file(path, "out of memory");
    inflating = gzip;
  }
  if (gzip) return inflate_into(out, n, path);
  if (raw_available() == 0 && !read_raw(path)) return 0;
  const std::size_t taken = std::min(n, raw_available());
  std::memcpy(out, raw.data() + raw_begin, taken);
  raw_begin += taken;
  return taken;
}

std::size_t LineSource::GzFile::inflate_into(char* out, std::size_t n, const std::string& path) {
  z.next_out = reinterpret_cast<Bytef*>(out);
  z.avail_out = static_cast<uInt>(n);
  while (z.avail_out == n && !ended) {
    if (raw_available() == 0 && !read_raw(path)) {
      throw IoError::in_file(path, "read failed: the gzip data is cut short");
    }
    z.next_in = raw.data() + raw_begin;
    z.avail_in = static_cast<uInt>(raw_available());
    const int rc = inflate(&z, Z_NO_FLUSH);
    raw_begin = raw_end - z.avail_in;
    if (rc == Z_STREAM_END) {
      next_member(path);
    } else if (rc != Z_OK && rc != Z_BUF_ERROR) {
      throw IoError::in_file(path,
                             std::string("read failed: ") + (z.msg ? z.msg : "bad gzip data"));
    }
  }
  return n - z.avail_out;
}

void LineSource::GzFile::next_member(const std::string& path) {
  while (raw_available() < 2 && read_raw(path)) {
  }
  if (raw_available() == 0) {
    ended = true;
    return;
  }
  if (raw_available() >= 2 && raw[raw_begin] == 0x1f && raw[raw_begin + 1] == 0x8b) {
    inflateReset(&z);  // gzip files may hold several members, one after the other (RFC 1952)
    return;
  }
  // Said where the lines before them end, once those are read (LineSource::refill).
  ended = true;
  junk_after_end = true;
}

LineSource::LineSource(std::string path) : path_(std::move(path)), file_(new GzFile) {
  refuse_impossible_path(path_);
  if (path_ == "-") {
    file_->fd = STDIN_FILENO;
    file_->owns_fd = false;
  } else {
    file_->fd = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
    if (file_->fd < 0) {
      throw IoError::in_file(path_, std::string("cannot open: ") + std::strerror(errno));
    }
  }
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
  std::size_t got = 0;
  try {
    got = file_->read(buffer_.data() + end_, kBlockBytes, path_);
  } catch (const IoError& e) {
    // Said at the line it stopped in: "log.csv.gz:5001: read failed: ...".
    const std::string what = e.what();
    throw IoError::at_line(path_, line_number_ + 1, what.substr(path_.size() + 2));
  }
  if (got == 0) {
    eof_ = true;
    if (file_->junk_after_end) {
      throw IoError::at_line(path_, line_number_ + (end_ > begin_ ? 2 : 1),
                             "bytes follow the end of its gzip data that are not gzip (a damaged "
                             "or appended file): not read past it");
    }
    return false;
  }
  end_ += got;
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
