// Text lines from Arduino / ESP32 / Teensy sketches and simulators: one sample per line, no
// checksum. Fields are separated by commas, semicolons, tabs or spaces. Lines end in CR, LF or
// CRLF. Two layouts:
//
//   * a column list, e.g. "t:ms,gx:dps,gy:dps,gz:dps,ax:g,ay:g,az:g": names and units as in
//     logs/column_layout.hpp (t, gx gy gz, ax ay az, mx my mz, _ to skip). A line may start with
//     a label ("Raw:", "a/g:") that is not a number: it is skipped. With a t column samples carry
//     the device's time, otherwise the arrival time.
//   * "motioncal": PJRC MotionCal's "Raw:ax,ay,az,gx,gy,gz,mx,my,mz" integer lines, with
//     MotionCal's scales (accel 1/8192 g, gyro 1/16 °/s, mag 0.1 µT per count). Timed on arrival.
//
// Lines that do not fit the layout count as malformed frames; the stream goes on.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include "imutrack/drivers/protocols/frame_decoder.hpp"
#include "imutrack/logs/column_layout.hpp"

namespace imutrack::ascii {

// The column list is the one every command's --columns takes (logs/column_layout.hpp).
using Column = LayoutColumn;
using Layout = ColumnLayout;

/// Parses a column list or "motioncal". Throws std::invalid_argument naming the bad column and
/// what was expected.
Layout parse_layout(std::string_view spec);

struct Protocol {
  static constexpr std::string_view kName = "ascii";
  static constexpr bool kGapsAreSeparators = true;  // CR and LF between lines
  static constexpr std::size_t kMaxFrameBytes = 512;

  explicit Protocol(std::string_view spec = "motioncal") : layout_(parse_layout(spec)) {}

  static const std::uint8_t* find_sync(const std::uint8_t* p, const std::uint8_t* end);
  FrameLength frame_length(const std::uint8_t* p, std::size_t available) const;
  static bool checksum_ok(const std::uint8_t*, std::size_t) { return true; }
  /// "uT", or "arbitrary" for a layout whose mag columns are `arb`.
  std::string_view mag_unit() const { return layout_.mag_unit; }
  FrameResult decode(const std::uint8_t* frame, std::size_t n, double host_time_s,
                     DeviceSample& out);

 private:
  Layout layout_;
};

using Decoder = FrameDecoder<Protocol>;

}  // namespace imutrack::ascii
