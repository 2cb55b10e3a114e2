// A first-in first-out window of items for a fixed-lag stage: pushed at the back, handed out from
// the front once enough come after them. Held in chunks that are used again once handed out, so
// it allocates only while it grows to the most it ever held, and never moves an item.
#pragma once

#include <algorithm>
#include <cstddef>
#include <deque>
#include <memory>
#include <vector>

namespace imutrack::detail {

template <typename Item>
class LagWindow {
 public:
  /// A new item at the back, left as it was (the caller fills in every field).
  Item& push_back() {
    if ((front_ + size_) / kChunkItems == chunks_.size()) {  // its chunk is not there yet
      if (spare_.empty()) {
        chunks_.push_back(std::make_unique_for_overwrite<Item[]>(kChunkItems));
      } else {
        chunks_.push_back(std::move(spare_.back()));
        spare_.pop_back();
      }
    }
    ++size_;
    peak_ = std::max(peak_, size_);
    return (*this)[size_ - 1];
  }
  /// The k-th item from the front.
  Item& operator[](std::size_t k) {
    const std::size_t i = front_ + k;
    return chunks_[i / kChunkItems][i % kChunkItems];
  }
  Item& back() { return (*this)[size_ - 1]; }
  void pop_front(std::size_t n) {
    front_ += n;
    size_ -= n;
    for (; front_ >= kChunkItems; front_ -= kChunkItems) {
      spare_.push_back(std::move(chunks_.front()));
      chunks_.pop_front();
    }
  }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  std::size_t peak() const { return peak_; }  ///< the most items it held at once

 private:
  static constexpr std::size_t kChunkItems = 512;  // under malloc's 128 kB mmap threshold
  std::deque<std::unique_ptr<Item[]>> chunks_;
  std::vector<std::unique_ptr<Item[]>> spare_;
  std::size_t front_ = 0;  ///< the front item's index in the first chunk
  std::size_t size_ = 0, peak_ = 0;
};

}  // namespace imutrack::detail
