#include "support/clockless_stream.hpp"

#include <algorithm>
#include <cmath>
#include <span>

#include "imutrack/drivers/protocols/decoder.hpp"
#include "imutrack/drivers/protocols/encoder.hpp"
#include "imutrack/drivers/timing/clockless_timing.hpp"
#include "support/serial_delivery.hpp"

namespace imutrack::testing {

namespace {

struct TimeCollector final : SampleSink {
  std::vector<double>* times_s;
  void on_sample(const DeviceSample& s) override {
    if (s.has_gyro) times_s->push_back(s.imu.t_s);
  }
};

}  // namespace

double lowest_standard_baud(const std::string& protocol, bool vectornav_ascii, double rate_hz,
                            const std::vector<ImuSample>& samples) {
  DecoderOptions options;
  options.vectornav_ascii = vectornav_ascii;
  const auto encoder = make_encoder(protocol, options);
  std::size_t longest = 0;
  std::vector<std::uint8_t> frame;
  for (const ImuSample& s : samples) {
    frame.clear();
    encoder->encode(s, frame);
    longest = std::max(longest, frame.size());
  }
  for (const double baud : {115200.0, 230400.0, 460800.0, 921600.0}) {
    if (rate_hz * static_cast<double>(longest) * 10 <= 0.8 * baud) return baud;
  }
  return 0;
}

ConingMotion clockless_stream_motion() {
  return ConingMotion{.half_cone_rad = 0.3, .cone_rate_rad_s = 2.0};
}

std::vector<ImuSample> clockless_stream_samples(double rate_hz, double seconds) {
  const ConingMotion motion = clockless_stream_motion();
  std::vector<ImuSample> samples = coning_samples(motion, rate_hz, seconds);
  // Gravity as the sensor sees it, so that every protocol sends its accelerometer frames too
  // (WitMotion's cycle is then two frames, as a real board's is at least).
  for (ImuSample& s : samples) {
    s.accel_m_s2 = motion.orientation(s.t_s).conjugate() * Eigen::Vector3d(0, 0, 9.81);
  }
  return samples;
}

ClocklessStreamBytes clockless_stream_bytes(const ClocklessStream& stream, double seconds,
                                            unsigned seed) {
  ClocklessStreamBytes out;
  out.samples = clockless_stream_samples(stream.rate_hz, seconds);
  DecoderOptions options;
  options.vectornav_ascii = stream.vectornav_ascii;
  const auto encoder = make_encoder(stream.protocol, options);
  SerialDeliveryModel model;
  model.rate_hz = stream.rate_hz;
  model.seconds = static_cast<double>(out.samples.size()) / stream.rate_hz;
  model.baud_bytes_per_s = stream.baud / 10.0;
  model.seed = seed;
  for (const ImuSample& s : out.samples) {
    const std::size_t before = out.bytes.size();
    encoder->encode(s, out.bytes);
    model.frame_bytes.push_back(out.bytes.size() - before);
  }
  SerialDelivery d = simulate_serial_delivery(model);
  out.true_times_s = std::move(d.true_times_s);
  out.packets = std::move(d.packets);
  return out;
}

ClocklessTimes time_clockless_bytes(const ClocklessStream& stream, const ClocklessStreamBytes& sent,
                                    double line_rate_baud) {
  DecoderOptions options;
  options.vectornav_ascii = stream.vectornav_ascii;
  const auto decoder = make_decoder(stream.protocol, options);
  ClocklessTiming timing;
  timing.set_line_rate(line_rate_baud);
  ClocklessTimes out;
  out.times_s.reserve(sent.true_times_s.size());
  TimeCollector sink;
  sink.times_s = &out.times_s;
  std::size_t begin = 0;
  for (const DeliveredPacket& p : sent.packets) {
    timing.feed(*decoder, std::span(sent.bytes).subspan(begin, p.end_byte - begin), p.arrival_s,
                sink);
    begin = p.end_byte;
  }
  out.times_by_bytes = timing.times_by_bytes();
  out.missing_periods = timing.clock().counters().missing_periods;
  return out;
}

TimeErrorFigures time_error_figures(const std::vector<double>& times_s,
                                    const std::vector<double>& true_times_s, double from_s) {
  std::vector<double> errors;
  for (std::size_t k = 0; k < times_s.size() && k < true_times_s.size(); ++k) {
    if (true_times_s[k] - true_times_s.front() >= from_s)
      errors.push_back(times_s[k] - true_times_s[k]);
  }
  TimeErrorFigures f;
  if (errors.empty()) return f;
  std::vector<double> sorted = errors;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2),
                   sorted.end());
  f.median_s = sorted[sorted.size() / 2];
  double sum2 = 0;
  for (const double e : errors) {
    sum2 += (e - f.median_s) * (e - f.median_s);
    f.worst_s = std::max(f.worst_s, std::abs(e - f.median_s));
  }
  f.rms_s = std::sqrt(sum2 / static_cast<double>(errors.size()));
  return f;
}

TimedClocklessStream time_clockless_stream(const ClocklessStream& stream, double seconds,
                                           double line_rate_baud, unsigned seed) {
  ClocklessStreamBytes sent = clockless_stream_bytes(stream, seconds, seed);
  TimedClocklessStream out;
  static_cast<ClocklessTimes&>(out) = time_clockless_bytes(stream, sent, line_rate_baud);
  out.samples = std::move(sent.samples);
  out.true_times_s = std::move(sent.true_times_s);
  return out;
}

}  // namespace imutrack::testing
