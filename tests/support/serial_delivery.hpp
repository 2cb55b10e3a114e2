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
  double baud_bytes_per_s = 0.0;      ///< 0: instantaneous (a pty); 11,520 for 115200 baud
  double crystal_ppm = 80.0;          ///< the sensor's clock runs this fast...
  double crystal_drift_ppm = 20.0;    ///< ... ± this, varying over minutes
  double latency_timer_s = 0.016;     ///< FTDI's default
  std::size_t packet_bytes = 62;      ///< payload of a 64-byte full-speed USB packet
  double host_jitter_s = 0.0003;      ///< scheduling delay before the read returns, up to
  unsigned seed = 1;
};

struct DeliveredChunk {
  double arrival_s;     ///< when the host's read returned it
  std::size_t samples;  ///< samples whose last byte came in this chunk
};

struct SerialDelivery {
  std::vector<double> true_times_s;  ///< sample k was taken at true_times_s[k]
  std::vector<DeliveredChunk> chunks;
};

SerialDelivery simulate_serial_delivery(const SerialDeliveryModel& model);

}  // namespace imutrack::testing
