#include "imutrack/daemon/stream_health.hpp"

#include <cstdio>

namespace imutrack::daemon {

namespace {
std::string percent(std::uint64_t part, std::uint64_t whole) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f%%",
                100.0 * static_cast<double>(part) / static_cast<double>(whole ? whole : 1));
  return text;
}
}  // namespace

void StreamHealth::connected(double now_s, const TrackerCounters& tracker) {
  *this = StreamHealth{};
  connected_s_ = now_s;
  tracker_at_connect_ = tracker;
}

std::string StreamHealth::check(double now_s, const StreamCounts& c, std::string_view protocol) {
  if (!warned_silent_ && c.decoder.frames == 0 && c.bytes > 0 &&
      now_s - connected_s_ >= kSilentDecoderS) {
    warned_silent_ = true;
    return std::to_string(c.bytes) + " bytes arrived in " +
           std::to_string(static_cast<int>(now_s - connected_s_)) + " s and none decodes as " +
           std::string(protocol) +
           ": is the device set to another protocol, baud rate or (ascii) column layout?";
  }
  if (!warned_skipped_ && c.bytes >= 1000 &&
      static_cast<double>(c.decoder.bytes_skipped) > kNotableShare * static_cast<double>(c.bytes)) {
    warned_skipped_ = true;
    return percent(c.decoder.bytes_skipped, c.bytes) + " of the bytes received were skipped (" +
           std::to_string(c.decoder.checksum_errors) +
           " checksum errors): line noise, a baud rate slightly off, or another protocol "
           "interleaved; counted in ?DEVICE";
  }
  const std::uint64_t refused =
      (c.tracker.rejected_non_finite - tracker_at_connect_.rejected_non_finite) +
      (c.tracker.rejected_implausible - tracker_at_connect_.rejected_implausible) +
      (c.tracker.rejected_time - tracker_at_connect_.rejected_time);
  if (!warned_dropped_ && c.samples >= 100 &&
      static_cast<double>(refused) > kNotableShare * static_cast<double>(c.samples)) {
    warned_dropped_ = true;
    return percent(refused, c.samples) +
           " of the samples were refused by the tracker (not finite, beyond any IMU's range, or "
           "time not after the previous); counted in ?DEVICE";
  }
  return {};
}

}  // namespace imutrack::daemon
