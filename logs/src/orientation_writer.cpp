#include "imutrack/logs/orientation_writer.hpp"

#include <stdexcept>

#include <charconv>
#include <cmath>
#include <cstring>
#include <numbers>

#include "imutrack/logs/csv_numbers.hpp"
#include "imutrack/tracker/euler_angles.hpp"
#include "tum_line.hpp"

namespace imutrack {

namespace {
constexpr int kDecimals = 9;
constexpr int kEulerDecimals = 6;  // 1e-6 degree, below any IMU's resolution
// 15 numbers of at most 32 bytes, their separators, and jsonl's names and brackets.
constexpr std::size_t kMaxLineBytes = 15 * 34 + 128;

// NaN (an --at time outside the log) as JSON has no NaN: null.
char* append_json_number(char* p, double x, int decimals) {
  return std::isfinite(x) ? append_fixed(p, x, decimals) : append_text(p, "null");
}

EulerAngles<double> euler_deg(const Estimate& e) {
  const EulerAngles<double> r = euler_angles_zyx(e.q);
  constexpr double deg = 180.0 / std::numbers::pi;
  return {r.roll_rad * deg, r.pitch_rad * deg, r.yaw_rad * deg};
}
}  // namespace

const char* orientation_format_name(OrientationFormat format) {
  switch (format) {
    case OrientationFormat::csv:
      return "csv";
    case OrientationFormat::jsonl:
      return "jsonl";
    case OrientationFormat::tum:
      return "tum";
    case OrientationFormat::mcap:
      return "mcap";
  }
  return "csv";
}

OrientationWriter::OrientationWriter(std::string path, OrientationFormat format, bool euler)
    : out_(std::move(path)), format_(format), euler_(euler) {
  if (format_ == OrientationFormat::mcap) {
    throw std::invalid_argument("OrientationWriter writes lines: mcap is McapEstimateWriter's");
  }
  if (format_ == OrientationFormat::csv) {
    out_.write_line(euler_ ? std::string(kCsvHeader) + ",roll_deg,pitch_deg,yaw_deg" : kCsvHeader);
  } else if (format_ == OrientationFormat::tum) {
    out_.write_line(tum::kHeader);
  }
}

void OrientationWriter::write(const Estimate& e) {
  char* p = out_.begin_line(kMaxLineBytes);
  switch (format_) {
    case OrientationFormat::csv: {
      const auto field = [&p](double x) {
        p = append_fixed<kDecimals>(p, x);
        *p++ = ',';
      };
      field(e.t_s);
      field(e.q.w());
      field(e.q.x());
      field(e.q.y());
      field(e.q.z());
      for (int i = 0; i < 3; ++i) field(e.omega_rad_s[i]);
      for (int i = 0; i < 3; ++i) field(e.bias_rad_s[i]);
      p = std::to_chars(p, p + 16, e.status).ptr;
      if (euler_) {
        const EulerAngles<double> a = euler_deg(e);
        for (const double v : {a.roll_rad, a.pitch_rad, a.yaw_rad}) {
          *p++ = ',';
          p = append_fixed(p, v, kEulerDecimals);
        }
      }
      break;
    }
    case OrientationFormat::jsonl: {
      const auto array = [&p](std::string_view name, std::initializer_list<double> values) {
        p = append_text(p, name);
        char separator = '[';
        for (const double v : values) {
          *p++ = separator;
          p = append_json_number(p, v, kDecimals);
          separator = ',';
        }
        *p++ = ']';
      };
      p = append_text(p, "{\"t_s\":");
      p = append_json_number(p, e.t_s, kDecimals);
      array(",\"q\":", {e.q.w(), e.q.x(), e.q.y(), e.q.z()});
      array(",\"omega_rad_s\":", {e.omega_rad_s.x(), e.omega_rad_s.y(), e.omega_rad_s.z()});
      array(",\"bias_rad_s\":", {e.bias_rad_s.x(), e.bias_rad_s.y(), e.bias_rad_s.z()});
      p = append_text(p, ",\"status\":");
      p = std::to_chars(p, p + 16, e.status).ptr;
      if (euler_) {
        const EulerAngles<double> a = euler_deg(e);
        p = append_text(p, ",\"roll_deg\":");
        p = append_json_number(p, a.roll_rad, kEulerDecimals);
        p = append_text(p, ",\"pitch_deg\":");
        p = append_json_number(p, a.pitch_rad, kEulerDecimals);
        p = append_text(p, ",\"yaw_deg\":");
        p = append_json_number(p, a.yaw_rad, kEulerDecimals);
      }
      *p++ = '}';
      break;
    }
    case OrientationFormat::tum:
    case OrientationFormat::mcap:  // refused by the constructor
      p = tum::append_line(p, e.t_s, e.q);
      break;
  }
  out_.commit_line(p);
}

}  // namespace imutrack
