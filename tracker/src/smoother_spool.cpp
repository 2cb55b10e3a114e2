#include "imutrack/tracker/smoother_spool.hpp"

#include <algorithm>

namespace imutrack {

void MemorySpool::append(std::span<const SpooledSample> samples) {
  for (const SpooledSample& s : samples) {
    if (size_ % kBlockSamples == 0) blocks_.emplace_back().reserve(kBlockSamples);
    blocks_.back().push_back(s);
    ++size_;
  }
}

void MemorySpool::read(std::size_t first, std::span<SpooledSample> out) {
  for (std::size_t done = 0; done < out.size();) {
    const std::size_t i = first + done;
    const std::vector<SpooledSample>& block = blocks_[i / kBlockSamples];
    const std::size_t from = i % kBlockSamples;
    const std::size_t n = std::min(out.size() - done, block.size() - from);
    std::copy_n(block.begin() + static_cast<std::ptrdiff_t>(from), n, out.begin() + done);
    done += n;
  }
}

void MemorySpool::write(std::size_t first, std::span<const SpooledSample> samples) {
  for (std::size_t done = 0; done < samples.size();) {
    const std::size_t i = first + done;
    std::vector<SpooledSample>& block = blocks_[i / kBlockSamples];
    const std::size_t from = i % kBlockSamples;
    const std::size_t n = std::min(samples.size() - done, block.size() - from);
    std::copy_n(samples.begin() + done, n, block.begin() + static_cast<std::ptrdiff_t>(from));
    done += n;
  }
}

}  // namespace imutrack
