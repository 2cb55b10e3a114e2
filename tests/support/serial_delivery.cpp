#include "support/serial_delivery.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <utility>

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
  std::size_t bytes_in = 0;            // bytes put on the wire so far
  double last_packet_s = 0.0;
  double wire_free_s = 0.0;
  const auto send = [&](double at_s) {
    const double arrival_s = at_s + jitter(rng);
    d.chunks.push_back({arrival_s, complete_in_buffer});
    // Reads return in order, even when the jitter would swap two close packets.
    d.packets.push_back(
        {d.packets.empty() ? arrival_s : std::max(arrival_s, d.packets.back().arrival_s),
         bytes_in});
    buffered = complete_in_buffer = 0;
    last_packet_s = at_s;
  };
  const double byte_s = m.baud_bytes_per_s > 0 ? 1.0 / m.baud_bytes_per_s : 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    double byte_time = std::max(d.true_times_s[k], wire_free_s);
    const std::size_t frame =
        m.frame_bytes.empty() ? m.bytes_per_sample : m.frame_bytes[k % m.frame_bytes.size()];
    for (std::size_t b = 0; b < frame; ++b) {
      byte_time += byte_s;
      // The latency timer ran out while bytes waited.
      while (buffered > 0 && last_packet_s + m.latency_timer_s <= byte_time) {
        send(last_packet_s + m.latency_timer_s);
      }
      if (buffered == 0 && last_packet_s + m.latency_timer_s <= byte_time) {
        last_packet_s = byte_time - std::fmod(byte_time - last_packet_s, m.latency_timer_s);
      }
      ++buffered;
      ++bytes_in;
      if (b + 1 == frame) ++complete_in_buffer;
      if (buffered == m.packet_bytes) send(std::ceil(byte_time * 1000.0) / 1000.0);
    }
    wire_free_s = byte_time;
  }
  if (buffered > 0) send(last_packet_s + m.latency_timer_s);
  // A packet of bytes that completes no sample still arrives; the clock sees chunks with samples.
  std::erase_if(d.chunks, [](const DeliveredChunk& c) { return c.samples == 0; });
  // A busy host's holds: the packets that come during one are read at its end. Its own random
  // numbers, so that the unloaded delivery stays the same for a seed.
  std::vector<std::pair<double, double>> holds;  // start, end, s
  if (m.loaded_for_s > 0.0 && m.loaded_holds_per_s > 0.0) {
    std::mt19937 load_rng(m.seed + 1000);
    std::exponential_distribution<double> next_hold(m.loaded_holds_per_s);
    std::uniform_real_distribution<double> hold(0.0, m.loaded_hold_s);
    const double until_s = 1.0 + m.loaded_from_s + m.loaded_for_s;
    for (double h = 1.0 + m.loaded_from_s + next_hold(load_rng); h < until_s;
         h += next_hold(load_rng)) {
      holds.emplace_back(h, h + hold(load_rng));
    }
  }
  std::size_t next = 0;
  for (DeliveredChunk& c : d.chunks) {
    while (next < holds.size() && holds[next].second <= c.arrival_s) ++next;
    for (std::size_t h = next; h < holds.size() && holds[h].first <= c.arrival_s; ++h) {
      c.arrival_s = std::max(c.arrival_s, holds[h].second);
    }
  }
  // Reads return in order even when the jitter would swap two close packets; a packet that came
  // while a read was held up returns with it.
  const std::size_t samples_per_read = std::max<std::size_t>(1, m.read_bytes / m.bytes_per_sample);
  constexpr double kReadAgain_s = 20e-6;  // the next read of a backlog
  std::vector<DeliveredChunk> reads;
  for (const DeliveredChunk& c : d.chunks) {
    if (reads.empty() || c.arrival_s > reads.back().arrival_s) {
      reads.push_back(c);
      continue;
    }
    std::size_t left = c.samples;
    while (left > 0) {
      if (reads.back().samples >= samples_per_read) {
        reads.push_back({reads.back().arrival_s + kReadAgain_s, 0});
      }
      const std::size_t take = std::min(left, samples_per_read - reads.back().samples);
      reads.back().samples += take;
      left -= take;
    }
  }
  d.chunks = std::move(reads);
  return d;
}

}  // namespace imutrack::testing
