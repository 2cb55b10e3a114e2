// Where bytes come from: a serial port, a pseudo-terminal, a raw capture or a plain dump. One small
// interface, so the daemon, `decode` and `replay` read them all alike.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace imutrack {

/// Seconds on the host's monotonic clock (CLOCK_MONOTONIC): the receive time of bytes from
/// devices without a clock of their own.
double host_monotonic_s();

struct ReadResult {
  enum Status : std::uint8_t {
    data,     ///< `bytes` bytes were read
    timeout,  ///< nothing arrived within the timeout
    gone,     ///< the device went away (unplugged, pty closed) or the file ended
    error,    ///< any other failure; `message` says what
  } status = timeout;
  std::size_t bytes = 0;
  double host_time_s = 0.0;  ///< when the bytes arrived (for captures: when they arrived then)
  std::string message;       ///< with error: what failed (empty otherwise)
};

class ByteSource {
 public:
  virtual ~ByteSource() = default;
  /// Reads at most buffer.size() bytes, waiting at most timeout_s seconds.
  virtual ReadResult read(std::span<std::uint8_t> buffer, double timeout_s) = 0;
  /// A file descriptor to poll for readability, or -1.
  virtual int poll_fd() const = 0;
  /// What it is, for logs: "/dev/ttyUSB0 at 115200 baud (libserialport)".
  virtual std::string describe() const = 0;
  /// The rate, bits/s, at which a UART sent these bytes one after another, when the source knows
  /// one did; 0 when none did or it cannot tell (a USB CDC-ACM device, a plain dump). Clockless
  /// timing bounds each sample by it (ClocklessTiming::set_line_rate).
  virtual double line_rate_baud() const { return 0.0; }
};

}  // namespace imutrack
