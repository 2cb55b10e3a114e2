// --offline's spool (smoother_spool.hpp) in a temporary file, so that the smoother's memory does
// not grow with the log: the file is made in $TMPDIR (or /tmp) and unlinked at once, so it goes
// with the process however that ends. 72 bytes a sample, read and written in the smoother's
// blocks; the page cache keeps what memory there is to spare.
#pragma once

#include <string>

#include "imutrack/tracker/smoother_spool.hpp"

namespace imutrack {

class TemporaryFileSpool final : public SmootherSpool {
 public:
  /// Makes the file in folder (throws IoError naming it when it cannot).
  explicit TemporaryFileSpool(std::string folder);
  ~TemporaryFileSpool() override;
  TemporaryFileSpool(const TemporaryFileSpool&) = delete;
  TemporaryFileSpool& operator=(const TemporaryFileSpool&) = delete;

  void append(std::span<const SpooledSample> samples) override;
  void read(std::size_t first, std::span<SpooledSample> out) override;
  void write(std::size_t first, std::span<const SpooledSample> samples) override;
  std::size_t size() const override { return size_; }

  /// $TMPDIR when set and not empty, else /tmp.
  static std::string default_folder();

 private:
  void write_at(std::size_t first, std::span<const SpooledSample> samples);

  std::string folder_;
  int fd_ = -1;
  std::size_t size_ = 0;
};

}  // namespace imutrack
