// A clockless protocol's real bytes (its encoder's frames for a coning motion) sent through the
// simulated USB-serial adapter of serial_delivery.hpp, read on a quiet host, decoded and timed by
// ClocklessTiming as the daemon times them. Seeded, so runs repeat.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "support/serial_delivery.hpp"
#include "support/synthetic_motion.hpp"

namespace imutrack::testing {

struct ClocklessStream {
  std::string protocol;          ///< witmotion, ascii or vectornav
  bool vectornav_ascii = false;  ///< $VNIMU lines (vectornav)
  double rate_hz = 100.0;
  double baud = 115200.0;  ///< the line's rate, bits/s (10 bits a byte)
};

struct ClocklessStreamBytes {
  std::vector<ImuSample> samples;        ///< the motion's samples, in the order they were sent
  std::vector<double> true_times_s;      ///< when sample k was taken (the sensor's crystal)
  std::vector<std::uint8_t> bytes;       ///< the stream, as the protocol's encoder wrote it
  std::vector<DeliveredPacket> packets;  ///< how the host read it (serial_delivery.hpp)
};

struct ClocklessTimes {
  std::vector<double> times_s;  ///< ClocklessTiming's times for the samples it delivered
  bool times_by_bytes = false;  ///< ClocklessTiming::times_by_bytes() at the end
  std::uint64_t missing_periods = 0;
};

struct TimedClocklessStream : ClocklessTimes {
  std::vector<ImuSample> samples;    ///< the motion's samples, in the order they were sent
  std::vector<double> true_times_s;  ///< when sample k was taken (the sensor's crystal)
};

/// The lowest standard baud rate at which the longest of these samples' frames, at rate_hz,
/// fill at most 80% of the line (10 bits a byte); 0 if none does (VectorNav's ~110-byte $VNIMU
/// records at 1 kHz would need more than 921600 baud).
double lowest_standard_baud(const std::string& protocol, bool vectornav_ascii, double rate_hz,
                            const std::vector<ImuSample>& samples);

/// The motion the streams carry: a coning gyro at 0.6 rad/s ...
ConingMotion clockless_stream_motion();
/// ... and its samples, with the accelerometer reading gravity.
std::vector<ImuSample> clockless_stream_samples(double rate_hz, double seconds);

/// `seconds` of the stream as bytes and the packets that carried them.
ClocklessStreamBytes clockless_stream_bytes(const ClocklessStream& stream, double seconds,
                                            unsigned seed = 1);

/// Those bytes decoded and timed as the daemon times them, packet by packet: `line_rate_baud` is
/// what ClocklessTiming is told the line runs at (0: nothing, times by the arrivals alone).
ClocklessTimes time_clockless_bytes(const ClocklessStream& stream, const ClocklessStreamBytes& sent,
                                    double line_rate_baud);

/// Times against the true ones, for the samples taken from_s after the first on: the error's
/// median (how late the times are of when the samples were taken: a constant no receiver can
/// see), and the RMS and worst of the error less that median.
struct TimeErrorFigures {
  double median_s = 0, rms_s = 0, worst_s = 0;
};
TimeErrorFigures time_error_figures(const std::vector<double>& times_s,
                                    const std::vector<double>& true_times_s, double from_s);

/// Both: `seconds` of the stream, sent and timed.
TimedClocklessStream time_clockless_stream(const ClocklessStream& stream, double seconds,
                                           double line_rate_baud, unsigned seed = 1);

}  // namespace imutrack::testing
