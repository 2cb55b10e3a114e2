#include "imutrack/replay/temporary_file_spool.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <type_traits>

#include "imutrack/logs/io_error.hpp"

namespace imutrack {

namespace {

static_assert(std::is_trivially_copyable_v<SpooledSample>);

// "FOLDER: the offline smoother's temporary file ($TMPDIR, else /tmp): WHAT: strerror"
IoError spool_error(const std::string& folder, const char* what) {
  return IoError::in_file(folder, std::string("the offline smoother's temporary file ($TMPDIR, "
                                              "else /tmp): ") +
                                      what + ": " + std::strerror(errno));
}

off_t offset_of(std::size_t index) {
  return static_cast<off_t>(index * sizeof(SpooledSample));
}

}  // namespace

std::string TemporaryFileSpool::default_folder() {
  const char* tmpdir = std::getenv("TMPDIR");
  return tmpdir && *tmpdir ? tmpdir : "/tmp";
}

TemporaryFileSpool::TemporaryFileSpool(std::string folder) : folder_(std::move(folder)) {
  refuse_impossible_path(folder_);
  std::string path = folder_ + "/imutrack-offline-XXXXXX";
  fd_ = ::mkstemp(path.data());
  if (fd_ < 0) throw spool_error(folder_, "cannot make it");
  ::unlink(path.c_str());  // gone with the process, however it ends
}

TemporaryFileSpool::~TemporaryFileSpool() {
  if (fd_ >= 0) ::close(fd_);
}

void TemporaryFileSpool::append(std::span<const SpooledSample> samples) {
  write_at(size_, samples);
  size_ += samples.size();
}

void TemporaryFileSpool::write(std::size_t first, std::span<const SpooledSample> samples) {
  write_at(first, samples);
}

void TemporaryFileSpool::write_at(std::size_t first, std::span<const SpooledSample> samples) {
  const char* bytes = reinterpret_cast<const char*>(samples.data());
  std::size_t left = samples.size_bytes();
  off_t at = offset_of(first);
  while (left > 0) {
    const ssize_t n = ::pwrite(fd_, bytes, left, at);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw spool_error(folder_, "write failed");
    bytes += n;
    at += n;
    left -= static_cast<std::size_t>(n);
  }
}

void TemporaryFileSpool::read(std::size_t first, std::span<SpooledSample> out) {
  char* bytes = reinterpret_cast<char*>(out.data());
  std::size_t left = out.size_bytes();
  off_t at = offset_of(first);
  while (left > 0) {
    const ssize_t n = ::pread(fd_, bytes, left, at);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw spool_error(folder_, "read failed");
    if (n == 0) {
      errno = EIO;  // shorter than what was written to it
      throw spool_error(folder_, "read failed");
    }
    bytes += n;
    at += n;
    left -= static_cast<std::size_t>(n);
  }
}

}  // namespace imutrack
