// The frame scanner every binary protocol shares: finds the sync bytes, waits for the header and
// then the whole frame, checks the length cap and the checksum, and hands valid frames to the
// protocol. On a bad length or checksum it drops exactly one byte and rescans what it already
// holds, since a real frame may start inside the false one.
//
// A Protocol provides:
//   static constexpr std::string_view kName;
//   static constexpr std::string_view kMagUnit;     // optional: the field's unit if not "uT"
//   static constexpr std::size_t kMaxFrameBytes;  // the cap on any frame
//   static constexpr bool kGapsAreSeparators;      // bytes find_sync passes over are line ends,
//                                                  // not lost data (not counted as skipped)
//   // The first byte in [p, end) that may start a frame, or end.
//   static const uint8_t* find_sync(const uint8_t* p, const uint8_t* end);
//   // Given `available` bytes from a sync candidate: how long its frame is, if it can tell yet.
//   FrameLength frame_length(const uint8_t* p, size_t available) const;
//   static bool checksum_ok(const uint8_t* frame, size_t n);
//   FrameResult decode(const uint8_t* frame, size_t n, double host_time_s, DeviceSample& out);
//   // optional, for a protocol that gathers a sample over several frames: the stream offset of
//   // the frame decode() gets next, for DeviceSample::frame_offset.
//   void set_frame_offset(uint64_t offset);
//   // optional, for such a protocol: a second sample the last decode() completed, if any.
//   bool take_completed(DeviceSample& out);
#pragma once

#include <algorithm>
#include <cstring>
#include <utility>
#include <vector>

#include "imutrack/drivers/protocols/decoder.hpp"

namespace imutrack {

/// What a protocol can tell of a frame from its first bytes.
struct FrameLength {
  enum Kind {
    need_more,    ///< cannot tell yet: wait for more bytes
    not_a_frame,  ///< the sync byte is not followed by the rest of a header: skip it
    invalid,      ///< a header whose length is over the cap or impossible: skip it, count it
    complete,
  } kind;
  std::size_t bytes = 0;  ///< with complete: the whole frame, never more than was available

  static FrameLength more() { return {need_more, 0}; }
  static FrameLength no_sync() { return {not_a_frame, 0}; }
  static FrameLength bad() { return {invalid, 0}; }
  /// n bytes, if that many are available; otherwise wait for them.
  static FrameLength of(std::size_t n, std::size_t available) {
    return n <= available ? FrameLength{complete, n} : more();
  }
};

enum class FrameResult {
  sample,     ///< a measurement: deliver `out`
  no_sample,  ///< a measurement frame without anything to deliver
  unknown,    ///< a valid frame of a type the decoder does not use
  malformed,  ///< valid checksum, but a field overruns the frame
};

template <typename Protocol>
class FrameDecoder final : public Decoder {
 public:
  template <typename... Args>
  explicit FrameDecoder(Args&&... args)
      : protocol_(std::forward<Args>(args)...), buffer_(2 * Protocol::kMaxFrameBytes) {}

  void feed(std::span<const std::uint8_t> bytes, double host_time_s, SampleSink& sink) override {
    while (!bytes.empty()) {
      const std::size_t n = std::min(bytes.size(), buffer_.size() - end_);
      std::memcpy(buffer_.data() + end_, bytes.data(), n);
      end_ += n;
      fed_ += n;
      bytes = bytes.subspan(n);
      scan(host_time_s, sink);
    }
  }

  const DecoderCounters& counters() const override { return counters_; }
  std::uint64_t bytes_fed() const override { return fed_; }
  std::size_t bytes_pending() const override { return end_; }
  std::string_view protocol() const override { return Protocol::kName; }
  std::string_view mag_unit() const override {
    if constexpr (requires { protocol_.mag_unit(); }) {
      return protocol_.mag_unit();  // set by the protocol's configuration (an ascii layout)
    } else if constexpr (requires { Protocol::kMagUnit; }) {
      return Protocol::kMagUnit;
    } else {
      return "uT";
    }
  }

 private:
  void skip(std::size_t& pos, std::size_t n) {
    pos += n;
    counters_.bytes_skipped += n;
  }

  void scan(double host_time_s, SampleSink& sink) {
    const std::uint8_t* data = buffer_.data();
    std::size_t pos = 0;
    while (pos < end_) {
      const std::uint8_t* sync = Protocol::find_sync(data + pos, data + end_);
      const auto gap = static_cast<std::size_t>(sync - (data + pos));
      if (Protocol::kGapsAreSeparators) {
        pos += gap;
      } else {
        skip(pos, gap);
      }
      if (pos == end_) break;
      const FrameLength length = protocol_.frame_length(data + pos, end_ - pos);
      if (length.kind == FrameLength::need_more) break;  // wait for the rest of the frame
      if (length.kind == FrameLength::not_a_frame) {
        skip(pos, 1);
        continue;
      }
      if (length.kind == FrameLength::invalid) {
        ++counters_.truncated_frames;
        skip(pos, 1);
        continue;
      }
      const std::size_t frame = length.bytes;
      if (!Protocol::checksum_ok(data + pos, frame)) {
        ++counters_.checksum_errors;
        skip(pos, 1);
        continue;
      }
      ++counters_.frames;
      sample_ = DeviceSample{};
      // A protocol that gathers a sample over several frames gives it its first frame's offset;
      // any other sample is its frame's.
      constexpr bool kGathers = requires(Protocol & p) {
        p.set_frame_offset(std::uint64_t{});
      };
      if constexpr (kGathers) protocol_.set_frame_offset(buffer_offset_ + pos);
      switch (protocol_.decode(data + pos, frame, host_time_s, sample_)) {
        case FrameResult::sample:
          if constexpr (!kGathers) sample_.frame_offset = buffer_offset_ + pos;
          do {
            ++counters_.samples;
            sink.on_sample(sample_);
          } while (take_completed());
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
    buffer_offset_ += pos;
  }

  // A second sample the frame just decoded completed, into sample_ (the optional hook).
  bool take_completed() {
    if constexpr (requires(Protocol & p, DeviceSample & s) { p.take_completed(s); }) {
      return protocol_.take_completed(sample_);
    } else {
      return false;
    }
  }

  Protocol protocol_;
  std::vector<std::uint8_t>
      buffer_;  ///< allocated once; holds at most one unfinished frame + a read
  std::size_t end_ = 0;
  std::uint64_t fed_ = 0;            ///< bytes fed in every call so far
  std::uint64_t buffer_offset_ = 0;  ///< stream offset of buffer_[0]
  DecoderCounters counters_;
  DeviceSample sample_;
};

}  // namespace imutrack
