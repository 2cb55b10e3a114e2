// The hand-off between two threads of replay's pipeline (read → track → write): batches of items
// from a producer to a consumer, in order, at most `batches` of them in flight, each batch's
// storage used again once the consumer is done with it. Either side can end it: the producer
// with finish() (and the error that stopped it, which the consumer raises after the last batch),
// the consumer with stop() (and its own error, which the producer raises at its next batch).
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <mutex>
#include <utility>
#include <vector>

namespace imutrack::detail {

template <typename Item>
class BatchQueue {
 public:
  BatchQueue(std::size_t batch_size, std::size_t batches)
      : batch_size_(batch_size > 0 ? batch_size : 1), batches_(batches > 0 ? batches : 1) {}

  std::size_t batch_size() const { return batch_size_; }

  /// Producer: an empty batch to fill, once fewer than `batches` are in flight. False once the
  /// consumer stopped (stop_error() says why, when it failed).
  bool acquire(std::vector<Item>& batch) {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [&] { return stopped_ || in_flight_ < batches_; });
    if (stopped_) return false;
    ++in_flight_;
    if (!spare_.empty()) {
      batch = std::move(spare_.back());
      spare_.pop_back();
    }
    lock.unlock();
    batch.clear();
    batch.reserve(batch_size_);
    return true;
  }

  /// Producer: hands an acquired batch on (an empty one is only counted back).
  void publish(std::vector<Item>&& batch) {
    std::lock_guard lock(mutex_);
    if (batch.empty()) {
      --in_flight_;
    } else {
      ready_.push_back(std::move(batch));
    }
    changed_.notify_all();
  }

  /// Producer: no more batches; `error` (null: none) is raised by the consumer after the last.
  void finish(std::exception_ptr error = nullptr) {
    std::lock_guard lock(mutex_);
    finished_ = true;
    finish_error_ = std::move(error);
    changed_.notify_all();
  }

  /// Consumer: gives back `batch` (the one it had, if any) and waits for the next. False at the
  /// end; then the producer's error, if it had one, is thrown.
  bool next(std::vector<Item>& batch) {
    std::unique_lock lock(mutex_);
    if (!batch.empty()) {
      spare_.push_back(std::move(batch));
      batch.clear();
      --in_flight_;
      changed_.notify_all();
    }
    changed_.wait(lock, [&] { return !ready_.empty() || finished_; });
    if (ready_.empty()) {
      if (finish_error_) std::rethrow_exception(std::exchange(finish_error_, nullptr));
      return false;
    }
    batch = std::move(ready_.front());
    ready_.pop_front();
    return true;
  }

  /// Consumer: no more batches wanted; `error` (null: none) is for the producer to raise.
  void stop(std::exception_ptr error = nullptr) {
    std::lock_guard lock(mutex_);
    stopped_ = true;
    stop_error_ = std::move(error);
    changed_.notify_all();
  }

  /// What the consumer stopped with (null: nothing, or it has not stopped).
  std::exception_ptr stop_error() {
    std::lock_guard lock(mutex_);
    return stop_error_;
  }

 private:
  const std::size_t batch_size_, batches_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::vector<Item>> ready_;   ///< published, not yet taken
  std::vector<std::vector<Item>> spare_;  ///< given back, for the producer to fill again
  std::size_t in_flight_ = 0;             ///< batches acquired and not yet given back
  bool finished_ = false, stopped_ = false;
  std::exception_ptr finish_error_, stop_error_;
};

}  // namespace imutrack::detail
