// The frame scanner every binary protocol shares: finds the sync bytes, waits for the header and
// then the whole frame, checks the length cap and the checksum, and hands valid frames to the
// protocol. On a bad length or checksum it drops exactly one byte and rescans what it already
// holds, since a real frame may start inside the false one.
//
// A Protocol provides:
//   static constexpr std::string_view kName;
//   static constexpr std::size_t kMaxFrameBytes;               // the cap on any frame
//   static constexpr std::uint8_t kSync0;                      // first sync byte
//   static bool sync_matches(const uint8_t* p, size_t avail);  // the rest of the sync, as far as
//                                                              // available (true if unknown yet)
//   static size_t header_bytes(const uint8_t* p, size_t avail);  // bytes needed to know the frame
//                                                                 // length; 0 if not known yet
//   static size_t frame_bytes(const uint8_t* p);               // whole frame; 0 if over the cap
//   static bool checksum_ok(const uint8_t* frame, size_t n);
//   FrameResult decode(const uint8_t* frame, size_t n, double host_time_s, DeviceSample& out);
#pragma once

#include <algorithm>
#include <cstring>
#include <vector>

#include "imutrack/drivers/decoder.hpp"

namespace imutrack {

enum class FrameResult {
  sample,     ///< a measurement: deliver `out`
  no_sample,  ///< a measurement frame without anything to deliver
  unknown,    ///< a valid frame of a type the decoder does not use
  malformed,  ///< valid checksum, but a field overruns the frame
};

template <typename Protocol>
class FrameDecoder final : public Decoder {
 public:
  FrameDecoder() : buffer_(2 * Protocol::kMaxFrameBytes) {}

  void feed(std::span<const std::uint8_t> bytes, double host_time_s, SampleSink& sink) override {
    while (!bytes.empty()) {
      const std::size_t n = std::min(bytes.size(), buffer_.size() - end_);
      std::memcpy(buffer_.data() + end_, bytes.data(), n);
      end_ += n;
      bytes = bytes.subspan(n);
      scan(host_time_s, sink);
    }
  }

  const DecoderCounters& counters() const override { return counters_; }
  std::string_view protocol() const override { return Protocol::kName; }

 private:
  void skip(std::size_t& pos, std::size_t n) {
    pos += n;
    counters_.bytes_skipped += n;
  }

  void scan(double host_time_s, SampleSink& sink) {
    const std::uint8_t* data = buffer_.data();
    std::size_t pos = 0;
    while (pos < end_) {
      const void* sync = std::memchr(data + pos, Protocol::kSync0, end_ - pos);
      if (!sync) {
        skip(pos, end_ - pos);
        break;
      }
      skip(pos, static_cast<std::size_t>(static_cast<const std::uint8_t*>(sync) - (data + pos)));
      const std::size_t available = end_ - pos;
      if (!Protocol::sync_matches(data + pos, available)) {
        skip(pos, 1);
        continue;
      }
      const std::size_t header = Protocol::header_bytes(data + pos, available);
      if (header == 0 || available < header) break;  // wait for the rest of the header
      const std::size_t frame = Protocol::frame_bytes(data + pos);
      if (frame == 0) {
        ++counters_.truncated_frames;
        skip(pos, 1);
        continue;
      }
      if (available < frame) break;  // wait for the rest of the frame
      if (!Protocol::checksum_ok(data + pos, frame)) {
        ++counters_.checksum_errors;
        skip(pos, 1);
        continue;
      }
      ++counters_.frames;
      sample_ = DeviceSample{};
      switch (protocol_.decode(data + pos, frame, host_time_s, sample_)) {
        case FrameResult::sample:
          ++counters_.samples;
          sink.on_sample(sample_);
          break;
        case FrameResult::unknown:
          ++counters_.unknown_messages;
          break;
        case FrameResult::malformed:
          ++counters_.truncated_frames;
          break;
        case FrameResult::no_sample:
          break;
      }
      pos += frame;
    }
    // Keep the unfinished frame (at most kMaxFrameBytes − 1 bytes) at the front.
    std::memmove(buffer_.data(), buffer_.data() + pos, end_ - pos);
    end_ -= pos;
  }

  Protocol protocol_;
  std::vector<std::uint8_t>
      buffer_;  ///< allocated once; holds at most one unfinished frame + a read
  std::size_t end_ = 0;
  DecoderCounters counters_;
  DeviceSample sample_;
};

}  // namespace imutrack
