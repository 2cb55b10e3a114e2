#include "imutrack/drivers/protocols/ascii_lines.hpp"

#include <algorithm>
#include <cstring>
#include <numbers>

#include "imutrack/logs/csv_numbers.hpp"

namespace imutrack::ascii {

namespace {

constexpr double kStandardGravity = 9.80665;
constexpr double kDegToRad = std::numbers::pi / 180.0;

bool is_separator(char c) {
  return c == ',' || c == ';' || c == '\t' || c == ' ';
}
bool is_line_end(std::uint8_t c) {
  return c == '\n' || c == '\r';
}

}  // namespace

Layout parse_layout(std::string_view spec) {
  Layout layout;
  if (spec == "motioncal") {
    layout.prefix = "Raw:";
    const double accel = kStandardGravity / 8192.0, gyro = kDegToRad / 16.0, mag = 0.1;
    const Column::Target targets[3] = {Column::accel, Column::gyro, Column::mag};
    const double factors[3] = {accel, gyro, mag};
    for (int g = 0; g < 3; ++g) {
      for (std::uint8_t axis = 0; axis < 3; ++axis) {
        layout.columns[layout.count++] = {targets[g], axis, factors[g]};
      }
    }
    layout.has_gyro = layout.has_accel = layout.has_mag = true;
    return layout;
  }
  return parse_column_layout(spec);
}

const std::uint8_t* Protocol::find_sync(const std::uint8_t* p, const std::uint8_t* end) {
  return std::find_if(p, end, [](std::uint8_t b) { return !is_line_end(b); });
}

FrameLength Protocol::frame_length(const std::uint8_t* p, std::size_t available) const {
  const std::uint8_t* end = p + std::min(available, kMaxFrameBytes);
  const std::uint8_t* eol = std::find_if(p, end, is_line_end);
  if (eol != end) return {FrameLength::complete, static_cast<std::size_t>(eol - p) + 1};
  return available < kMaxFrameBytes ? FrameLength::more() : FrameLength::bad();
}

FrameResult Protocol::decode(const std::uint8_t* frame, std::size_t n, double host_time_s,
                             DeviceSample& out) {
  std::string_view line(reinterpret_cast<const char*>(frame), n - 1);  // without the terminator
  if (!layout_.prefix.empty()) {
    if (line.substr(0, layout_.prefix.size()) != layout_.prefix) return FrameResult::unknown;
    line.remove_prefix(layout_.prefix.size());
  }
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero(), accel = gyro, mag = gyro;
  double t = host_time_s;
  std::size_t column = 0;
  std::size_t pos = 0;
  bool first_token = true;
  while (pos < line.size()) {
    while (pos < line.size() && is_separator(line[pos])) ++pos;
    if (pos == line.size()) break;
    std::size_t end = pos;
    while (end < line.size() && !is_separator(line[end])) ++end;
    const std::string_view token = line.substr(pos, end - pos);
    pos = end;
    double value;
    if (!parse_number(token, value)) {
      // A leading label ("a/g:") is allowed; any other non-number is not.
      if (first_token && layout_.prefix.empty()) {
        first_token = false;
        continue;
      }
      return FrameResult::malformed;
    }
    first_token = false;
    if (column == layout_.count) return FrameResult::malformed;
    const Column& c = layout_.columns[column++];
    const double si = value * c.to_si;
    switch (c.target) {
      case Column::time:
        t = si;
        break;
      case Column::gyro:
        gyro[c.axis] = si;
        break;
      case Column::accel:
        accel[c.axis] = si;
        break;
      case Column::mag:
        mag[c.axis] = si;
        break;
      case Column::skip:
        break;
    }
  }
  if (column == 0 && line.empty()) return FrameResult::no_sample;
  if (column != layout_.count) return FrameResult::malformed;
  out.imu.t_s = t;
  out.imu.time_source = layout_.has_time ? TimeSource::device : TimeSource::host;
  out.imu.gyro_rad_s = gyro;
  out.has_gyro = true;
  if (layout_.has_accel) out.imu.accel_m_s2 = accel;
  if (layout_.has_mag) out.imu.mag_uT = mag;
  return FrameResult::sample;
}

}  // namespace imutrack::ascii
