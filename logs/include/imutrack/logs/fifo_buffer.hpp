// A first-in first-out queue over one vector whose storage is reused: once it has grown to what is
// held at a time, pushing and popping allocate nothing (a std::deque of 100-byte elements
// allocates a node every few of them). The front is moved down only when at least half the vector
// has been popped, so each element is moved at most once on average.
#pragma once

#include <cstddef>
#include <iterator>
#include <vector>

namespace imutrack {

template <typename T>
class FifoBuffer {
 public:
  void push_back(const T& value) { items_.push_back(value); }
  void pop_front() {
    if (++head_ >= items_.size()) {
      items_.clear();
      head_ = 0;
    } else if (head_ >= kCompactAt && 2 * head_ >= items_.size()) {
      items_.erase(items_.begin(), items_.begin() + static_cast<std::ptrdiff_t>(head_));
      head_ = 0;
    }
  }
  T& front() { return items_[head_]; }
  T& operator[](std::size_t i) { return items_[head_ + i]; }
  const T& operator[](std::size_t i) const { return items_[head_ + i]; }
  std::size_t size() const { return items_.size() - head_; }
  bool empty() const { return size() == 0; }

 private:
  static constexpr std::size_t kCompactAt = 1024;  ///< popped elements before the front moves
  std::vector<T> items_;
  std::size_t head_ = 0;
};

}  // namespace imutrack
