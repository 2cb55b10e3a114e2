// A bounded queue of protocol lines between the daemon's loop and the MQTT publisher's thread.
// Full, it drops its oldest line for the new one (and counts it): the loop never waits for a slow
// or absent broker, and what reaches the broker when it is back is the newest. The slots are
// allocated once, at construction; pushing and popping lines up to the slot size copy and swap,
// never allocate.
#pragma once

#include <cstddef>
#include <cstdint>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

namespace imutrack::mqtt {

class LineQueue {
 public:
  LineQueue(std::size_t capacity, std::size_t line_bytes) : slots_(capacity) {
    for (auto& s : slots_) s.reserve(line_bytes);
  }

  /// Adds a line (without its newline), dropping the oldest when full. Holds the lock for one
  /// copy of one line.
  void push(std::string_view line) noexcept {
    while (!line.empty() && line.back() == '\n') line.remove_suffix(1);
    std::lock_guard lock(mutex_);
    if (size_ == slots_.size()) {
      first_ = (first_ + 1) % slots_.size();
      --size_;
      ++dropped_;
    }
    std::string& slot = slots_[(first_ + size_) % slots_.size()];
    try {
      slot.assign(line);
    } catch (...) {  // out of memory for an oversized line: not queued
      ++dropped_;
      return;
    }
    ++size_;
  }

  /// Moves the oldest line into out (swapping buffers, so neither allocates); false when empty.
  bool pop(std::string& out) {
    std::lock_guard lock(mutex_);
    if (size_ == 0) return false;
    out.swap(slots_[first_]);
    first_ = (first_ + 1) % slots_.size();
    --size_;
    return true;
  }

  std::size_t size() const {
    std::lock_guard lock(mutex_);
    return size_;
  }
  std::uint64_t dropped() const {  ///< lines pushed out by newer ones, or too long to store
    std::lock_guard lock(mutex_);
    return dropped_;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<std::string> slots_;
  std::size_t first_ = 0, size_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace imutrack::mqtt
