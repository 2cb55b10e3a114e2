#include "support/serial_delivery.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace imutrack::testing {

SerialDelivery simulate_serial_delivery(const SerialDeliveryModel& m) {
  SerialDelivery d;
  std::mt19937 rng(m.seed);
  std::uniform_real_distribution<double> jitter(0.0, m.host_jitter_s);
  const double period = 1.0 / m.rate_hz;
  const auto n = static_cast<std::size_t>(m.seconds * m.rate_hz);
  d.true_times_s.reserve(n);
  double t = 1.0;  // the host's clock reads 1 s when the sensor starts
  for (std::size_t k = 0; k < n; ++k) {
    d.true_times_s.push_back(t);
    const double ppm =
        m.crystal_ppm + m.crystal_drift_ppm * std::sin(2 * std::numbers::pi * t / 240);
    t += period / (1.0 + 1e-6 * ppm);
  }
  // Bytes on the wire, then packets: full (at the next 1 ms USB frame) or on the latency timer.
  std::size_t buffered = 0;            // bytes in the adapter
  std::size_t complete_in_buffer = 0;  // samples whose last byte is buffered
  double last_packet_s = 0.0;
  double wire_free_s = 0.0;
  const auto send = [&](double at_s) {
    d.chunks.push_back({at_s + jitter(rng), complete_in_buffer});
    buffered = complete_in_buffer = 0;
    last_packet_s = at_s;
  };
  const double byte_s = m.baud_bytes_per_s > 0 ? 1.0 / m.baud_bytes_per_s : 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    double byte_time = std::max(d.true_times_s[k], wire_free_s);
    for (std::size_t b = 0; b < m.bytes_per_sample; ++b) {
      byte_time += byte_s;
      // The latency timer ran out while bytes waited.
      while (buffered > 0 && last_packet_s + m.latency_timer_s <= byte_time) {
        send(last_packet_s + m.latency_timer_s);
      }
      if (buffered == 0 && last_packet_s + m.latency_timer_s <= byte_time) {
        last_packet_s = byte_time - std::fmod(byte_time - last_packet_s, m.latency_timer_s);
      }
      ++buffered;
      if (b + 1 == m.bytes_per_sample) ++complete_in_buffer;
      if (buffered == m.packet_bytes) send(std::ceil(byte_time * 1000.0) / 1000.0);
    }
    wire_free_s = byte_time;
  }
  if (buffered > 0) send(last_packet_s + m.latency_timer_s);
  // A packet of bytes that completes no sample still arrives; the clock sees chunks with samples.
  std::erase_if(d.chunks, [](const DeliveredChunk& c) { return c.samples == 0; });
  // Reads return in order even when the jitter would swap two close packets.
  for (std::size_t i = 1; i < d.chunks.size(); ++i) {
    d.chunks[i].arrival_s = std::max(d.chunks[i].arrival_s, d.chunks[i - 1].arrival_s);
  }
  return d;
}

}  // namespace imutrack::testing
