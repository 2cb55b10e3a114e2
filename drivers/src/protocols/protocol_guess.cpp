#include "imutrack/drivers/protocols/protocol_guess.hpp"

namespace imutrack {

struct ProtocolSniffer::Candidate final : SampleSink {
  std::unique_ptr<Decoder> decoder;
  std::uint64_t samples = 0;
  std::uint64_t first_chunk_samples = 0;  ///< a backlog the port held may come all at once
  bool accel = false, mag = false, device_clock = false;
  double first_t_s = 0.0, last_t_s = 0.0;

  void on_sample(const DeviceSample& s) override {
    if (!s.has_gyro) return;
    if (samples == 0) first_t_s = s.imu.t_s;
    if (s.imu.t_s == first_t_s) ++first_chunk_samples;
    last_t_s = s.imu.t_s;
    ++samples;
    accel = accel || s.imu.accel_m_s2.has_value();
    mag = mag || s.imu.mag_uT.has_value();
    device_clock = s.imu.time_source == TimeSource::device;
  }
};

ProtocolSniffer::ProtocolSniffer() {
  for (const std::string& name : decoder_protocols()) {
    auto c = std::make_unique<Candidate>();
    c->decoder = make_decoder(name);
    candidates_.push_back(std::move(c));
  }
}

ProtocolSniffer::~ProtocolSniffer() = default;

void ProtocolSniffer::feed(std::span<const std::uint8_t> bytes, double host_time_s) {
  bytes_ += bytes.size();
  for (auto& c : candidates_) c->decoder->feed(bytes, host_time_s, *c);
}

ProtocolGuess ProtocolSniffer::best(double listened_s) const {
  ProtocolGuess g;
  g.bytes = bytes_;
  const Candidate* winner = nullptr;
  for (const auto& c : candidates_) {
    const DecoderCounters& n = c->decoder->counters();
    const double share =
        bytes_ ? 1.0 - static_cast<double>(n.bytes_skipped) / static_cast<double>(bytes_) : 0.0;
    if (c->samples < 3 || share < 0.5) continue;
    if (!winner || c->samples > winner->samples) winner = c.get();
  }
  if (!winner) return g;
  const DecoderCounters& n = winner->decoder->counters();
  g.protocol = std::string(winner->decoder->protocol());
  g.frames = n.frames;
  g.samples = winner->samples;
  g.decoded_share = 1.0 - static_cast<double>(n.bytes_skipped) / static_cast<double>(bytes_);
  g.has_accel = winner->accel;
  g.has_mag = winner->mag;
  g.device_clock = winner->device_clock;
  // Over the samples' own times: the device's clock, or (without one) the arrivals after the
  // first chunk, which may hold what the port buffered before the listening began.
  const double span_s = winner->last_t_s - winner->first_t_s;
  const std::uint64_t after_first =
      winner->device_clock ? winner->samples - 1 : winner->samples - winner->first_chunk_samples;
  g.rate_hz = span_s > 0 && after_first > 0 ? static_cast<double>(after_first) / span_s
                                            : static_cast<double>(winner->samples) / listened_s;
  return g;
}

}  // namespace imutrack
