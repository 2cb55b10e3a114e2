// Replay's last stage on a thread of its own: the estimates go to ReplayOutputs (resampled,
// scored, formatted and written) on a writer thread while the tracker makes the next ones, in
// batches through a BatchQueue. What the outputs get, and in what order, is what they would get
// on the caller's thread; an error the writer meets is raised on the caller's thread at its next
// batch, or by finish().
#pragma once

#include <optional>
#include <thread>
#include <vector>

#include "batch_queue.hpp"
#include "replay_outputs.hpp"

namespace imutrack {

class WriteBehindOutputs {
 public:
  /// threaded false: each estimate goes to outputs at once, on the caller's thread.
  WriteBehindOutputs(ReplayOutputs& outputs, bool threaded);
  /// Waits for the writer (after finish(), it has nothing left to do).
  ~WriteBehindOutputs();
  WriteBehindOutputs(const WriteBehindOutputs&) = delete;
  WriteBehindOutputs& operator=(const WriteBehindOutputs&) = delete;

  /// One estimate, in time order (as ReplayOutputs::consume). Throws what the writer threw.
  /// reading: the sample the estimate is of, for an output that records readings too
  /// (ReplayOutputs::wants_readings()); null otherwise.
  void consume(const Estimate& e, TrackingMode mode, const ImuSample* reading = nullptr);
  /// After the last estimate: waits until the writer has consumed every one, and throws what it
  /// threw. The caller then finishes the outputs.
  void finish();

 private:
  struct Item {
    Estimate estimate;
    TrackingMode mode;
    std::optional<ImuSample> reading;
  };
  void write_until_the_end();
  void hand_on();

  ReplayOutputs& outputs_;
  std::optional<detail::BatchQueue<Item>> queue_;
  std::vector<Item> batch_;
  std::thread writer_;
};

}  // namespace imutrack
