// An emulated IMU on a pseudo-terminal. It plays samples through a protocol's encoder, paced by
// the samples' own timestamps (speed times real time), with faults injected on demand: flipped
// bytes, dropped bytes, and unplugging (the pty closes, as a USB adapter does when pulled, and a
// new one appears after a pause). It can deliver as real hardware does: a sensor crystal that
// runs off and drifts, and a USB-serial adapter that holds bytes in packets (an FTDI chip sends
// 62 bytes at once, or what it has when its 16 ms latency timer runs out), with jitter. A stable
// symbolic link, like a udev rule's, follows each new pty so a reader can reopen the same path.
// Everything downstream can be tested without hardware.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "imutrack/drivers/protocols/decoder.hpp"
#include "imutrack/drivers/protocols/encoder.hpp"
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
  unsigned seed = 1;  ///< for the fault injection and the jitter, so runs repeat
  /// The device's clock jumps once, by clock_jump_s, at this time of its stream, s (a brown-out
  /// that restarts it: clock_jump_s = −clock_jump_at_s; a glitch forward: a day). Only the times
  /// sent change: the samples still come when due.
  std::optional<double> clock_jump_at_s;
  double clock_jump_s = 0.0;

  // Delivery like real hardware (all off by default: each sample written when due).
  double crystal_ppm = 0.0;        ///< the sensor's clock runs this fast (parts per million)
  double crystal_drift_ppm = 0.0;  ///< ... ± this, in a 4-minute cycle
  /// An adapter's latency timer, s (FTDI's default: 0.016): bytes wait in its buffer until it
  /// holds adapter_packet_bytes or the timer runs out. 0: no adapter.
  double adapter_latency_s = 0.0;
  std::size_t adapter_packet_bytes = 62;  ///< a 64-byte full-speed USB packet, less 2 status
  /// The sensor's UART rate, bits/s: a frame's bytes leave it one by one (10 bits a byte), into
  /// the adapter if there is one, else written when the last has left (a native port). 0: a
  /// frame's bytes all at once, as a USB CDC device sends them.
  double baud = 0.0;
  double jitter_s = 0.0;  ///< each packet leaves up to this much later, s
  /// Keep the host time at which each sample was taken (true_times_s()), for tests.
  bool keep_true_times = false;
};

struct EmulatorCounters {
  std::uint64_t samples_sent = 0;
  std::uint64_t bytes_sent = 0;
  std::uint64_t bytes_corrupted = 0;
  std::uint64_t bytes_dropped = 0;
  std::uint64_t disconnects = 0;
  std::uint64_t bytes_unread = 0;  ///< lost because the reader fell behind and the pty was full
  /// The most a write went out after it was due, s: the host woke the emulator that late. A
  /// sample's true time does not know of it, so a reader's times may seem off by as much.
  double most_late_s = 0.0;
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
  /// With keep_true_times: when each sample sent was taken, host monotonic seconds (the time
  /// a perfect receiver would give it, before the adapter held its bytes back).
  const std::vector<double>& true_times_s() const { return true_times_s_; }
  struct LateWrite {
    double due_s;   ///< host monotonic seconds
    double late_s;  ///< how much later it went out
  };
  /// With keep_true_times: the writes that went out over half a millisecond late.
  const std::vector<LateWrite>& late_writes() const { return late_writes_; }

 private:
  void open_pty();
  void close_pty();
  void send(std::vector<std::uint8_t>& bytes);
  bool deliver(std::vector<std::uint8_t>& bytes, double due, const std::atomic<bool>& stop);
  bool wait_until(double deadline, const std::atomic<bool>& stop);
  void flush_adapter();
  void note_lateness(double due_s);
  void drain(const std::atomic<bool>& stop);

  EmulatorOptions options_;
  std::vector<ImuSample> samples_;
  std::unique_ptr<Encoder> encoder_;
  int master_fd_ = -1;
  int slave_hold_fd_ = -1;  ///< keeps the pty open until a reader has it, so no early hang-up
  std::string slave_path_;
  std::mt19937 rng_;
  EmulatorCounters counters_;
  std::vector<double> true_times_s_;
  std::vector<LateWrite> late_writes_;
  struct WireByte {
    std::uint8_t value;
    double arrives_s;  ///< when its last bit reaches the adapter, host monotonic seconds
  };
  std::deque<WireByte> wire_;           ///< bytes on their way to the adapter
  double wire_free_s_ = 0.0;            ///< the UART finishes its current byte then
  std::vector<std::uint8_t> adapter_;   ///< bytes the adapter holds
  double adapter_timer_start_s_ = 0.0;  ///< the latency timer runs from here
};

}  // namespace imutrack
