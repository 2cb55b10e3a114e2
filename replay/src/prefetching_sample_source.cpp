#include "imutrack/replay/prefetching_sample_source.hpp"

#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>

namespace imutrack {

struct PrefetchingSampleSource::Shared {
  std::unique_ptr<SampleSource> source;
  std::size_t batch_size = 0, batches = 0;
  std::mutex mutex;
  std::condition_variable changed;
  std::deque<std::vector<ImuSample>> ready;   ///< read, not yet handed out
  std::vector<std::vector<ImuSample>> spare;  ///< handed out, for the reader to fill again
  std::size_t in_flight = 0;                  ///< batches ready or being filled
  bool finished = false;                      ///< the reader is done (end or error)
  bool stop = false;                          ///< the consumer is gone
  bool exited = false;                        ///< the reader thread returned
  std::exception_ptr error;
  std::string cut_last_row, time_note;

  void read_then_exit() {
    read();
    std::lock_guard lock(mutex);
    exited = true;
    changed.notify_all();
  }

  // The reader thread: fills batches until the end, an error, or stop.
  void read() {
    for (;;) {
      std::vector<ImuSample> batch;
      {
        std::unique_lock lock(mutex);
        changed.wait(lock, [&] { return stop || in_flight < batches; });
        if (stop) return;
        ++in_flight;
        if (!spare.empty()) {
          batch = std::move(spare.back());
          spare.pop_back();
        }
      }
      batch.clear();
      batch.reserve(batch_size);
      bool end = false;
      std::exception_ptr failure;
      try {
        ImuSample s;
        while (batch.size() < batch_size && !(end = !source->next(s))) batch.push_back(s);
      } catch (...) {
        failure = std::current_exception();
        end = true;
      }
      std::lock_guard lock(mutex);
      if (!batch.empty()) {
        ready.push_back(std::move(batch));
      } else {
        --in_flight;
      }
      if (end) {
        error = failure;
        if (!failure) {
          cut_last_row = source->cut_last_row();
          time_note = source->time_note();
        }
        finished = true;
        changed.notify_all();
        return;
      }
      changed.notify_all();
    }
  }
};

PrefetchingSampleSource::PrefetchingSampleSource(std::unique_ptr<SampleSource> source,
                                                 std::size_t batch_size, std::size_t batches)
    : shared_(std::make_shared<Shared>()) {
  columns_note_ = source->columns_note();  // known from the header, before any row
  shared_->source = std::move(source);
  shared_->batch_size = batch_size > 0 ? batch_size : 1;
  shared_->batches = batches > 0 ? batches : 1;
  std::thread([shared = shared_] { shared->read_then_exit(); }).detach();
}

PrefetchingSampleSource::~PrefetchingSampleSource() {
  std::unique_lock lock(shared_->mutex);
  shared_->stop = true;
  shared_->changed.notify_all();
  // The reader stops at its next batch, within milliseconds; one blocked in a read (a pipe that
  // stays open) is not waited for.
  shared_->changed.wait_for(lock, std::chrono::seconds(1), [&] { return shared_->exited; });
}

bool PrefetchingSampleSource::next(ImuSample& sample) {
  if (position_ < current_.size()) {
    sample = current_[position_++];
    return true;
  }
  std::unique_lock lock(shared_->mutex);
  if (!current_.empty()) {  // handed out: the reader may fill it again
    shared_->spare.push_back(std::move(current_));
    current_.clear();
    --shared_->in_flight;
    shared_->changed.notify_all();
  }
  shared_->changed.wait(lock, [&] { return !shared_->ready.empty() || shared_->finished; });
  if (shared_->ready.empty()) {
    if (shared_->error) std::rethrow_exception(std::exchange(shared_->error, nullptr));
    return false;
  }
  current_ = std::move(shared_->ready.front());
  shared_->ready.pop_front();
  position_ = 0;
  lock.unlock();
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
