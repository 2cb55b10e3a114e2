// Where the offline smoother keeps the log between its forward and its backward pass: the one
// thing it must hold whole, because the backward pass starts at the log's end. The smoother
// reads and writes it in blocks, front to back and back to front; an implementation may keep it
// in memory (MemorySpool, for logs already in memory) or on disk (the replay's temporary file),
// so that the smoother's own memory does not grow with the log.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace imutrack {

/// One sample as the smoother keeps it: the time as a double, the readings as floats (24-bit
/// mantissas, more than any IMU's 16-bit samples), and what the passes found at it.
struct SpooledSample {
  double t_s = 0;
  std::array<float, 3> gyro_rad_s{}, accel_m_s2{}, mag_uT{};
  std::array<float, 3> bias_rad_s{};  ///< the forward pass's, then the fused one
  float bias_sigma_rad_s = 0;         ///< the same's σ
  std::uint32_t status = 0;           ///< the forward pass's flags, then the fused ones
  std::uint8_t has = 0;               ///< which readings it has (the smoother's bits)
  std::uint8_t padding[7]{};  ///< named, so that every byte a spool file is given is defined
};
static_assert(sizeof(SpooledSample) == 72);

class SmootherSpool {
 public:
  virtual ~SmootherSpool() = default;
  /// Adds samples after the last one. Throws std::runtime_error (with what failed) on an I/O
  /// error.
  virtual void append(std::span<const SpooledSample> samples) = 0;
  /// Reads out.size() samples from index first (which must exist); throws as append.
  virtual void read(std::size_t first, std::span<SpooledSample> out) = 0;
  /// Replaces the samples from index first (which must exist); throws as append.
  virtual void write(std::size_t first, std::span<const SpooledSample> samples) = 0;
  virtual std::size_t size() const = 0;
};

/// The spool in memory, in blocks (it grows without a reallocation's copy of what it holds).
class MemorySpool final : public SmootherSpool {
 public:
  void append(std::span<const SpooledSample> samples) override;
  void read(std::size_t first, std::span<SpooledSample> out) override;
  void write(std::size_t first, std::span<const SpooledSample> samples) override;
  std::size_t size() const override { return size_; }

 private:
  static constexpr std::size_t kBlockSamples = 1024;  // 72 kB: under malloc's mmap threshold
  std::vector<std::vector<SpooledSample>> blocks_;
  std::size_t size_ = 0;
};

}  // namespace imutrack
