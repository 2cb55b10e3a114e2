// How a USB-serial adapter delivers a clockless sensor's stream to the host, simulated with known
// true times: the sensor takes sample k at t_k = k·T·(1 + crystal error, drifting), sends its
// bytes at the baud rate, and an FTDI-like chip forwards them in packets: when 62 bytes are
// buffered (at the next 1 ms USB frame), or when its latency timer runs out with bytes waiting.
// The host reads each packet after a scheduling delay. Seeded, so runs repeat.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace imutrack::testing {

struct SerialDeliveryModel {
  double rate_hz = 100.0;
  double seconds = 60.0;
  std::size_t bytes_per_sample = 33;  ///< WitMotion: three 11-byte packets a sample
  /// Each sample's frame length, bytes, cycled (a text line's length varies with its digits);
  /// empty: bytes_per_sample each.
  std::vector<std::size_t> frame_bytes;
  double baud_bytes_per_s = 0.0;    ///< 0: instantaneous (a pty); 11,520 for 115200 baud
  double crystal_ppm = 80.0;        ///< the sensor's clock runs this fast...
  double crystal_drift_ppm = 20.0;  ///< ... ± this, varying over minutes
  double latency_timer_s = 0.016;   ///< FTDI's default
  std::size_t packet_bytes = 62;    ///< payload of a 64-byte full-speed USB packet
  double host_jitter_s = 0.0003;    ///< scheduling delay before the read returns, up to
  /// A busy host (other programs starting, a build or a test suite in parallel): for
  /// loaded_for_s from loaded_from_s after the sensor's first sample, s, the reader is held up
  /// loaded_holds_per_s times a second (at random) for up to loaded_hold_s each time, and what
  /// came meanwhile returns in one read at the end of the hold.
  double loaded_from_s = 0.0;
  double loaded_for_s = 0.0;
  double loaded_holds_per_s = 20.0;
  double loaded_hold_s = 0.03;
  /// The most one read returns, bytes: the tty layer's buffer (n_tty's 4 KB), so that what piled
  /// up during a hold comes in several reads, all at its end.
  std::size_t read_bytes = 4095;
  unsigned seed = 1;
};

struct DeliveredChunk {
  double arrival_s;     ///< when the host's read returned it
  std::size_t samples;  ///< samples whose last byte came in this chunk
};

/// One packet as the host reads it on a quiet host: the stream's bytes before end_byte have
/// arrived. For feeding the bytes themselves to a decoder (the busy host is not modelled here).
struct DeliveredPacket {
  double arrival_s;
  std::size_t end_byte;
};

struct SerialDelivery {
  std::vector<double> true_times_s;  ///< sample k was taken at true_times_s[k]
  std::vector<DeliveredChunk> chunks;
  std::vector<DeliveredPacket> packets;  ///< every packet, in order, those without a sample too
};

SerialDelivery simulate_serial_delivery(const SerialDeliveryModel& model);

}  // namespace imutrack::testing
