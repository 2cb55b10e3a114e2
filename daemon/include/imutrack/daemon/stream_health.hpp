// What a user must hear about the device's stream, said once per connection when it becomes a
// share worth their attention, with the reason; the counts themselves are always in ?DEVICE. No
// drop, skip or refusal is silent:
// - bytes arrive but no frame decodes for a few seconds: the wrong protocol, baud or layout;
// - more than 1% of the bytes skipped by the decoder: line noise, or a baud rate off;
// - more than 1% of the samples refused by the tracker (not finite, implausible, time not after
//   the previous one).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "imutrack/drivers/protocols/decoder.hpp"
#include "imutrack/tracker/tracker.hpp"

namespace imutrack::daemon {

struct StreamCounts {
  std::uint64_t bytes = 0;    ///< received on this connection
  DecoderCounters decoder;    ///< this connection's decoder
  std::uint64_t samples = 0;  ///< with a rate, delivered by the decoder
  TrackerCounters tracker;    ///< over the daemon's life
};

class StreamHealth {
 public:
  /// Bytes without a frame this long, s: warn (the check runs once a second, so by 5 s).
  static constexpr double kSilentDecoderS = 4.0;
  static constexpr double kNotableShare = 0.01;  ///< a share of drops or skips to warn about

  /// A new connection at now_s (host monotonic seconds): every warning may be said again.
  void connected(double now_s, const TrackerCounters& tracker);
  /// The warning to log now, if one has just become due; empty otherwise.
  std::string check(double now_s, const StreamCounts& counts, std::string_view protocol);

 private:
  double connected_s_ = 0.0;
  TrackerCounters tracker_at_connect_;
  bool warned_silent_ = false, warned_skipped_ = false, warned_dropped_ = false;
};

}  // namespace imutrack::daemon
