// A one-line mailbox between the daemon's loop and the web view's threads: the loop puts the
// newest line in, each browser's thread takes the newest out when it is due to send. Lines in
// between are skipped, never queued: a page that draws at display rate wants the newest
// orientation, not a backlog. put() never waits: when a reader holds the lock (for the time of
// one copy of one line), that line is skipped and counted.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <string>
#include <string_view>

namespace imutrack::web {

class LatestLine {
 public:
  /// Lines up to capacity bytes are put without allocating; a longer one allocates once.
  explicit LatestLine(std::size_t capacity = 1024) { line_.reserve(capacity); }

  /// Replaces the line (from the daemon's loop). Never blocks.
  void put(std::string_view line) noexcept {
    std::unique_lock lock(mutex_, std::try_to_lock);
    if (!lock.owns_lock()) {
      ++skipped_;
      return;
    }
    try {
      line_.assign(line);
    } catch (...) {  // out of memory for an oversized line: keep the older one
      ++skipped_;
      return;
    }
    ++version_;
  }

  /// Copies the line into out if it changed since `seen` (a version an earlier take returned,
  /// 0 at first) and returns its version; returns `seen` when nothing newer came.
  std::uint64_t take_if_newer(std::uint64_t seen, std::string& out) const {
    std::lock_guard lock(mutex_);
    if (version_ == seen) return seen;
    out = line_;
    return version_;
  }

  /// Lines put while a reader held the lock, or too long to store.
  std::uint64_t skipped() const { return skipped_.load(); }

 private:
  mutable std::mutex mutex_;
  std::string line_;
  std::uint64_t version_ = 0;
  std::atomic<std::uint64_t> skipped_{0};  ///< counted without the lock, when it was taken
};

}  // namespace imutrack::web
