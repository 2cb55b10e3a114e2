// An emulated IMU on a pseudo-terminal. It plays samples through a protocol's encoder, paced by
// the samples' own timestamps (speed times real time), with faults injected on demand: flipped
// bytes, dropped bytes, and unplugging (the pty closes, as a USB adapter does when pulled, and a
// new one appears after a pause). A stable symbolic link, like a udev rule's, follows each new pty
// so a reader can reopen the same path. Everything downstream can be tested without hardware.
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "imutrack/drivers/decoder.hpp"
#include "imutrack/drivers/encoder.hpp"
#include "imutrack/tracker/imu_sample.hpp"

namespace imutrack {

struct EmulatorOptions {
  std::string protocol;             ///< one of decoder_protocols()
  DecoderOptions protocol_options;  ///< the ascii layout
  std::string link_path;            ///< symlink to the current pty; empty: none
  double speed = 1.0;               ///< playback speed, times real time
  bool loop = false;                ///< start over at the end of the samples
  double corrupt_rate = 0.0;        ///< probability that a byte is flipped (XOR with 1..255)
  double drop_rate = 0.0;           ///< probability that a byte is left out
  std::optional<double> disconnect_after_s;  ///< unplug after this long (wall clock, seconds)
  double reconnect_after_s = 1.0;            ///< and replug after this pause (seconds)
  unsigned seed = 1;                         ///< for the fault injection, so runs repeat
};

struct EmulatorCounters {
  std::uint64_t samples_sent = 0;
  std::uint64_t bytes_sent = 0;
  std::uint64_t bytes_corrupted = 0;
  std::uint64_t bytes_dropped = 0;
  std::uint64_t disconnects = 0;
  std::uint64_t bytes_unread = 0;  ///< lost because the reader fell behind and the pty was full
};

class EmulatedImu {
 public:
  /// Opens the first pty (and the link). Throws IoError if it cannot, std::invalid_argument for an
  /// unknown protocol.
  EmulatedImu(EmulatorOptions options, std::vector<ImuSample> samples);
  ~EmulatedImu();
  EmulatedImu(const EmulatedImu&) = delete;
  EmulatedImu& operator=(const EmulatedImu&) = delete;

  /// The current pty's device path (/dev/pts/N).
  const std::string& device_path() const { return slave_path_; }
  /// Plays until the samples end (without loop) or `stop` becomes true. Returns the counters.
  EmulatorCounters run(const std::atomic<bool>& stop);
  const EmulatorCounters& counters() const { return counters_; }

 private:
  void open_pty();
  void close_pty();
  void send(std::vector<std::uint8_t>& bytes);
  void drain(const std::atomic<bool>& stop);

  EmulatorOptions options_;
  std::vector<ImuSample> samples_;
  std::unique_ptr<Encoder> encoder_;
  int master_fd_ = -1;
  int slave_hold_fd_ = -1;  ///< keeps the pty open until a reader has it, so no early hang-up
  std::string slave_path_;
  std::mt19937 rng_;
  EmulatorCounters counters_;
};

}  // namespace imutrack
