// The daemon's serial device while it is open: the port, the protocol's decoder, what arrived since
// it opened (for the stream health checks), the sniffer that names the protocol the bytes look
// like until the first frame decodes; and across connections the decoder counters of the earlier
// ones and the schedule of attempts to open it again (ReconnectSchedule). The daemon's loop reads
// it and says what happened; this class neither logs nor decides.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "imutrack/daemon/daemon_config.hpp"
#include "imutrack/daemon/reconnect_schedule.hpp"
#include "imutrack/drivers/protocols/decoder.hpp"
#include "imutrack/drivers/protocols/protocol_guess.hpp"
#include "imutrack/drivers/serial/byte_source.hpp"

namespace imutrack::daemon {

class DeviceConnection {
 public:
  /// The first 64 KiB of a stream that does not decode tell the sniffer enough (it runs five
  /// decoders on every byte).
  static constexpr std::uint64_t kSniffedBytes = 65536;

  /// The device, baud rate, protocol and reconnect cap of `config`, which must outlive this.
  explicit DeviceConnection(const DaemonConfig& config);
  ~DeviceConnection();

  /// Opens the port and makes its decoder. Throws the attempt's IoError (SerialPortBusy when
  /// another program holds the port); the caller schedules the next attempt.
  void open();
  /// Closes the port, keeping its decoder's counters, and schedules the next attempt at now_s.
  void close(double now_s);
  bool is_open() const { return port_ != nullptr; }

  ByteSource& port() { return *port_; }
  const ByteSource& port() const { return *port_; }
  Decoder& decoder() { return *decoder_; }
  /// The port's descriptor to poll for bytes; -1 when closed or when it has none.
  int poll_fd() const { return port_ ? port_->poll_fd() : -1; }

  /// Counts a chunk of bytes read, and shows it to the sniffer while it listens.
  void note_bytes(std::span<const std::uint8_t> bytes, double host_time_s);
  void note_sample() { ++samples_; }
  std::uint64_t bytes() const { return bytes_; }      ///< since it opened
  std::uint64_t samples() const { return samples_; }  ///< with a gyro reading, since it opened
  /// The decoders' counters over every connection, this one included.
  DecoderCounters counters() const;

  /// The protocol the bytes look like, when they do not decode; empty once the sniffer stopped.
  std::string sniffed_protocol(double listened_s) const;
  void stop_sniffing() { sniffer_.reset(); }

  ReconnectSchedule& schedule() { return schedule_; }
  const ReconnectSchedule& schedule() const { return schedule_; }

 private:
  const DaemonConfig& config_;
  std::unique_ptr<ByteSource> port_;
  std::unique_ptr<Decoder> decoder_;
  std::unique_ptr<ProtocolSniffer> sniffer_;
  std::uint64_t bytes_ = 0;
  std::uint64_t samples_ = 0;
  DecoderCounters past_counters_;  ///< summed over the decoders of earlier connections
  ReconnectSchedule schedule_;
};

}  // namespace imutrack::daemon
