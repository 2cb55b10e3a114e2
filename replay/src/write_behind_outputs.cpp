#include "write_behind_outputs.hpp"

#include <exception>
#include <utility>

namespace imutrack {

namespace {

// Estimates a batch, and batches in flight: 4 × 4096 × 160 bytes, 2.6 MB.
constexpr std::size_t kBatchEstimates = 4096, kBatches = 8;

}  // namespace

WriteBehindOutputs::WriteBehindOutputs(ReplayOutputs& outputs, bool threaded) : outputs_(outputs) {
  if (!threaded) return;
  queue_.emplace(kBatchEstimates, kBatches);
  queue_->acquire(batch_);
  writer_ = std::thread([this] { write_until_the_end(); });
}

WriteBehindOutputs::~WriteBehindOutputs() {
  if (!writer_.joinable()) return;
  queue_->finish();  // an error on the caller's side: the writer ends after what it was given
  writer_.join();
}

void WriteBehindOutputs::write_until_the_end() {
  std::vector<Item> batch;
  try {
    while (queue_->next(batch)) {
      for (const Item& item : batch) {
        outputs_.consume(item.estimate, item.mode, item.reading ? &*item.reading : nullptr);
      }
    }
  } catch (...) {
    queue_->stop(std::current_exception());
  }
}

void WriteBehindOutputs::consume(const Estimate& e, TrackingMode mode, const ImuSample* reading) {
  if (!queue_) {
    outputs_.consume(e, mode, reading);
    return;
  }
  batch_.push_back({e, mode, std::nullopt});
  if (reading) batch_.back().reading = *reading;
  if (batch_.size() == queue_->batch_size()) hand_on();
}

void WriteBehindOutputs::hand_on() {
  queue_->publish(std::move(batch_));
  if (!queue_->acquire(batch_)) std::rethrow_exception(queue_->stop_error());
}

void WriteBehindOutputs::finish() {
  if (!queue_) return;
  queue_->publish(std::move(batch_));
  queue_->finish();
  writer_.join();
  if (const std::exception_ptr error = queue_->stop_error()) std::rethrow_exception(error);
}

}  // namespace imutrack
