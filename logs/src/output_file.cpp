#include "imutrack/logs/output_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <utility>

#include "imutrack/logs/io_error.hpp"

namespace imutrack {

namespace {

std::string errno_text(const char* what) {
  return std::string(what) + ": " + std::strerror(errno);
}

// The permission bits a plain creat(2) would give: 0666 less the umask, or those of the file it
// replaces (mkstemp makes 0600, which would hide a replaced output from its group).
mode_t mode_for(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) return st.st_mode & 07777;
  const mode_t mask = ::umask(0);
  ::umask(mask);
  return 0666 & ~mask;
}

// The temporaries open now, for remove_output_temporaries() in a signal handler: fixed slots (a
// handler may not allocate), each claimed by a compare-exchange and published once its path is in.
constexpr int kTrackedTemporaries = 64;
enum SlotState : int { kFree, kClaimed, kPublished };
struct TrackedTemporary {
  std::atomic<int> state{kFree};
  char path[PATH_MAX];
};
TrackedTemporary g_temporaries[kTrackedTemporaries];

int track_temporary(const std::string& path) {
  if (path.size() >= PATH_MAX) return -1;
  for (int i = 0; i < kTrackedTemporaries; ++i) {
    int expected = kFree;
    if (g_temporaries[i].state.compare_exchange_strong(expected, kClaimed)) {
      std::memcpy(g_temporaries[i].path, path.c_str(), path.size() + 1);
      g_temporaries[i].state.store(kPublished);
      return i;
    }
  }
  return -1;  // more open at once than slots: that one is only removed by its owner
}

void untrack_temporary(int& slot) {
  if (slot >= 0) g_temporaries[slot].state.store(kFree);
  slot = -1;
}

}  // namespace

void remove_output_temporaries() noexcept {
  for (TrackedTemporary& t : g_temporaries) {
    if (t.state.load() == kPublished) ::unlink(t.path);
  }
}

std::string numbered_path(const std::string& path, int n) {
  const std::size_t slash = path.rfind('/');
  const std::size_t name_start = slash == std::string::npos ? 0 : slash + 1;
  std::size_t dot = path.rfind('.');
  // A leading dot (".hidden") is part of the name, not an extension.
  if (dot == std::string::npos || dot <= name_start) dot = path.size();
  return path.substr(0, dot) + "." + std::to_string(n) + path.substr(dot);
}

OutputFile::OutputFile(std::string path, OutputMode mode) : path_(std::move(path)) {
  refuse_impossible_path(path_);
  if (path_ == "-") {
    fd_ = STDOUT_FILENO;
    return;
  }
  if (mode == OutputMode::new_file) {
    for (int n = 0; n < 10000; ++n) {
      const std::string candidate = n == 0 ? path_ : numbered_path(path_, n);
      fd_ = ::open(candidate.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
      if (fd_ >= 0) {
        path_ = candidate;
        return;
      }
      if (errno != EEXIST) throw IoError::in_file(candidate, errno_text("cannot create"));
    }
    throw IoError::in_file(path_, "cannot create: 10000 numbered files exist already");
  }
  // Not a file to replace: a device (-o /dev/null), a pipe (-o >(gzip >x.gz), a FIFO) or a
  // terminal is written to as it is. Renaming a temporary over it would replace the device or
  // pipe with a file (/dev/null among them).
  struct stat st {};
  if (::stat(path_.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) throw IoError::in_file(path_, "is a folder, not a file to write");
    if (!S_ISREG(st.st_mode)) {
      fd_ = ::open(path_.c_str(), O_WRONLY | O_CLOEXEC);
      if (fd_ < 0) throw IoError::in_file(path_, errno_text("cannot open for writing"));
      return;
    }
  }
  const std::size_t slash = path_.rfind('/');
  const std::string folder = slash == std::string::npos ? "" : path_.substr(0, slash + 1);
  const std::string name = slash == std::string::npos ? path_ : path_.substr(slash + 1);
  std::string pattern = folder + "." + name + ".tmp-XXXXXX";
  fd_ = ::mkostemp(pattern.data(), O_CLOEXEC);
  if (fd_ < 0) throw IoError::in_file(path_, errno_text("cannot write (a file in its folder)"));
  temporary_ = pattern;
  tracked_ = track_temporary(temporary_);
  if (::fchmod(fd_, mode_for(path_)) != 0) {
    const std::string message = errno_text("cannot set the mode of its temporary file");
    ::close(std::exchange(fd_, -1));
    ::unlink(temporary_.c_str());
    untrack_temporary(tracked_);
    throw IoError::in_file(path_, message);
  }
}

OutputFile::OutputFile(OutputFile&& other) noexcept
    : path_(std::move(other.path_)),
      temporary_(std::move(other.temporary_)),
      fd_(std::exchange(other.fd_, -1)),
      tracked_(std::exchange(other.tracked_, -1)) {}

OutputFile::~OutputFile() {
  if (fd_ < 0 || fd_ == STDOUT_FILENO) return;
  ::close(fd_);
  if (!temporary_.empty()) ::unlink(temporary_.c_str());
  untrack_temporary(tracked_);
}

void OutputFile::write_all(std::string_view data) {
  if (fd_ == STDOUT_FILENO) std::fflush(stdout);  // what stdio holds goes first
  while (!data.empty()) {
    const ssize_t n = ::write(fd_, data.data(), data.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      throw IoError::in_file(path_, errno_text("write failed"));
    }
    data.remove_prefix(static_cast<std::size_t>(n));
  }
}

void OutputFile::commit() {
  if (fd_ < 0 || fd_ == STDOUT_FILENO) return;
  const int fd = std::exchange(fd_, -1);
  if (::close(fd) != 0) {
    const std::string message = errno_text("close failed");
    if (!temporary_.empty()) ::unlink(temporary_.c_str());
    untrack_temporary(tracked_);
    throw IoError::in_file(path_, message);
  }
  if (temporary_.empty()) return;
  // Untracked after the rename: a signal in between only unlinks a name that is gone.
  const bool renamed = ::rename(temporary_.c_str(), path_.c_str()) == 0;
  const std::string message = renamed ? "" : errno_text("cannot replace");
  if (!renamed) ::unlink(temporary_.c_str());
  untrack_temporary(tracked_);
  if (!renamed) throw IoError::in_file(path_, message);
  temporary_.clear();
}

void write_file_replacing(const std::string& path, std::string_view text) {
  OutputFile out(path, OutputMode::replace);
  out.write_all(text);
  out.commit();
}

}  // namespace imutrack
