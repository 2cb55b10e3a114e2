// A sample source read ahead on a thread of its own: the log is read, inflated and parsed on one
// core while the tracker and the output writer run on another (replay's pipeline). The samples,
// their order and the errors are the source's own: an error is raised by next() where the source
// raised it, after every sample before it was handed out. Bounded: at most `batches` batches of
// `batch_size` samples wait at a time.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "imutrack/logs/sample_source.hpp"

namespace imutrack {

class PrefetchingSampleSource final : public SampleSource {
 public:
  explicit PrefetchingSampleSource(std::unique_ptr<SampleSource> source,
                                   std::size_t batch_size = 4096, std::size_t batches = 4);
  /// Stops the reader. One blocked in a read that never returns (a pipe left open) is left to
  /// finish on its own: it holds the shared state, not this object.
  ~PrefetchingSampleSource() override;
  PrefetchingSampleSource(const PrefetchingSampleSource&) = delete;
  PrefetchingSampleSource& operator=(const PrefetchingSampleSource&) = delete;

  bool next(ImuSample& sample) override;
  std::string cut_last_row() const override;
  std::string time_note() const override;
  std::string columns_note() const override { return columns_note_; }
  std::optional<std::int64_t> utc_start_ns() const override { return utc_start_ns_; }

 private:
  struct Shared;
  std::shared_ptr<Shared> shared_;
  std::vector<ImuSample> current_;
  std::size_t position_ = 0;
  std::string columns_note_;
  std::optional<std::int64_t> utc_start_ns_;
};

}  // namespace imutrack
