// Which protocol a stream of bytes speaks: every decoder reads the same bytes, and the one that
// makes samples of most of them wins. What `imutrack probe` and the daemon's wrong-protocol
// warning say.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "imutrack/drivers/protocols/decoder.hpp"
#include "imutrack/drivers/protocols/device_sample.hpp"

namespace imutrack {

struct ProtocolGuess {
  std::string protocol;  ///< empty: nothing recognised
  std::uint64_t bytes = 0;
  std::uint64_t frames = 0;
  std::uint64_t samples = 0;   ///< with a rate
  double decoded_share = 0.0;  ///< of the bytes, those not skipped by the decoder
  bool has_accel = false, has_mag = false;
  bool device_clock = false;  ///< the samples carry the device's time
  double rate_hz = 0.0;       ///< samples a second (device clock, else over the listening)
};

class ProtocolSniffer {
 public:
  /// Decoders for every protocol (the ascii one with the MotionCal layout).
  ProtocolSniffer();
  ~ProtocolSniffer();
  void feed(std::span<const std::uint8_t> bytes, double host_time_s);
  /// The best protocol so far: the most samples, from at least 3 and half of the bytes.
  ProtocolGuess best(double listened_s) const;

 private:
  struct Candidate;
  std::vector<std::unique_ptr<Candidate>> candidates_;
  std::uint64_t bytes_ = 0;
};

}  // namespace imutrack
