#include "imutrack/replay/prefetching_sample_source.hpp"

#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>

#include "batch_queue.hpp"

namespace imutrack {

struct PrefetchingSampleSource::Shared {
  Shared(std::unique_ptr<SampleSource> from, std::size_t batch_size, std::size_t batches)
      : source(std::move(from)), queue(batch_size, batches) {}

  std::unique_ptr<SampleSource> source;
  detail::BatchQueue<ImuSample> queue;
  std::mutex mutex;  ///< for what follows
  std::condition_variable exit_changed;
  bool exited = false;  ///< the reader thread returned
  std::string cut_last_row, time_note;

  void read_then_exit() {
    read();
    std::lock_guard lock(mutex);
    exited = true;
    exit_changed.notify_all();
  }

  // The reader thread: fills batches until the end, an error, or the consumer's stop.
  void read() {
    std::vector<ImuSample> batch;
    while (queue.acquire(batch)) {
      bool end = false;
      try {
        ImuSample s;
        while (batch.size() < queue.batch_size() && !(end = !source->next(s))) batch.push_back(s);
      } catch (...) {
        queue.publish(std::move(batch));
        queue.finish(std::current_exception());
        return;
      }
      if (end) {
        {
          std::lock_guard lock(mutex);
          cut_last_row = source->cut_last_row();
          time_note = source->time_note();
        }
        queue.publish(std::move(batch));
        queue.finish();
        return;
      }
      queue.publish(std::move(batch));
    }
  }
};

PrefetchingSampleSource::PrefetchingSampleSource(std::unique_ptr<SampleSource> source,
                                                 std::size_t batch_size, std::size_t batches) {
  columns_note_ = source->columns_note();  // known from the header, before any row
  utc_start_ns_ = source->utc_start_ns();
  shared_ = std::make_shared<Shared>(std::move(source), batch_size, batches);
  std::thread([shared = shared_] { shared->read_then_exit(); }).detach();
}

PrefetchingSampleSource::~PrefetchingSampleSource() {
  shared_->queue.stop();
  // The reader stops at its next batch, within milliseconds; one blocked in a read (a pipe that
  // stays open) is not waited for.
  std::unique_lock lock(shared_->mutex);
  shared_->exit_changed.wait_for(lock, std::chrono::seconds(1), [&] { return shared_->exited; });
}

bool PrefetchingSampleSource::next(ImuSample& sample) {
  if (position_ == current_.size()) {
    position_ = 0;
    if (!shared_->queue.next(current_)) return false;  // current_ given back: empty
  }
  sample = current_[position_++];
  return true;
}

std::string PrefetchingSampleSource::cut_last_row() const {
  std::lock_guard lock(shared_->mutex);
  return shared_->cut_last_row;
}

std::string PrefetchingSampleSource::time_note() const {
  std::lock_guard lock(shared_->mutex);
  return shared_->time_note;
}

}  // namespace imutrack
