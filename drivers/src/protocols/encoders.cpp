#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "imutrack/drivers/protocols/ascii_lines.hpp"
#include "imutrack/drivers/protocols/big_endian.hpp"
#include "imutrack/drivers/protocols/encoder.hpp"
#include "imutrack/drivers/protocols/little_endian.hpp"
#include "imutrack/drivers/protocols/mip.hpp"
#include "imutrack/drivers/protocols/vectornav.hpp"
#include "imutrack/drivers/protocols/witmotion.hpp"
#include "imutrack/drivers/protocols/xsens_mtdata2.hpp"
#include "imutrack/logs/csv_numbers.hpp"

namespace imutrack {

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

void append_f32_be(std::vector<std::uint8_t>& out, double v) {
  std::uint8_t b[4];
  wire::put_f32_be(b, static_cast<float>(v));
  out.insert(out.end(), b, b + 4);
}
void append_f32_le(std::vector<std::uint8_t>& out, double v) {
  std::uint8_t b[4];
  wire::put_f32_le(b, static_cast<float>(v));
  out.insert(out.end(), b, b + 4);
}
std::uint64_t nanoseconds(double t_s) {
  return t_s <= 0 ? 0 : static_cast<std::uint64_t>(std::llround(t_s * 1e9));
}

}  // namespace

namespace xsens {
void encode_mtdata2(const ImuSample& s, std::uint16_t packet_counter,
                    std::vector<std::uint8_t>& out) {
  const std::size_t start = out.size();
  out.insert(out.end(), {kPreamble, kBusMaster, kMidMtData2, 0});
  const auto packet = [&out](std::uint16_t xdi, std::uint8_t size) {
    out.push_back(static_cast<std::uint8_t>(xdi >> 8));
    out.push_back(static_cast<std::uint8_t>(xdi));
    out.push_back(size);
  };
  packet(kPacketCounter, 2);
  out.push_back(static_cast<std::uint8_t>(packet_counter >> 8));
  out.push_back(static_cast<std::uint8_t>(packet_counter));
  packet(kSampleTimeFine, 4);
  const auto ticks = static_cast<std::uint32_t>(
      static_cast<std::uint64_t>(std::llround(std::max(0.0, s.t_s) * kSampleTimeFineHz)));
  std::uint8_t b[4];
  wire::put_u32_be(b, ticks);
  out.insert(out.end(), b, b + 4);
  packet(kRateOfTurn, 12);
  for (int i = 0; i < 3; ++i) append_f32_be(out, s.gyro_rad_s[i]);
  if (s.accel_m_s2) {
    packet(kAcceleration, 12);
    for (int i = 0; i < 3; ++i) append_f32_be(out, (*s.accel_m_s2)[i]);
  }
  out[start + 3] = static_cast<std::uint8_t>(out.size() - start - 4);
  out.push_back(checksum_for(out.data() + start + 1, out.size() - start - 1));
}
}  // namespace xsens

namespace mip {
void encode_sensor_data(const ImuSample& s, std::vector<std::uint8_t>& out) {
  const std::size_t start = out.size();
  out.insert(out.end(), {kSync1, kSync2, kSensorDataSet, 0});
  out.insert(out.end(), {10, kReferenceTime});
  std::uint8_t b[8];
  wire::put_u64_be(b, nanoseconds(s.t_s));
  out.insert(out.end(), b, b + 8);
  const auto vector_field = [&out](std::uint8_t descriptor, const Eigen::Vector3d& v) {
    out.insert(out.end(), {14, descriptor});
    for (int i = 0; i < 3; ++i) append_f32_be(out, v[i]);
  };
  if (s.accel_m_s2) vector_field(kScaledAccel, *s.accel_m_s2 / kStandardGravity);
  vector_field(kScaledGyro, s.gyro_rad_s);
  if (s.mag_uT) vector_field(kScaledMag, *s.mag_uT / kMicroteslaPerGauss);
  out[start + 3] = static_cast<std::uint8_t>(out.size() - start - 4);
  const std::uint16_t ck = fletcher16(out.data() + start, out.size() - start);
  out.push_back(static_cast<std::uint8_t>(ck >> 8));
  out.push_back(static_cast<std::uint8_t>(ck));
}
}  // namespace mip

namespace vectornav {
void encode_binary(const ImuSample& s, std::vector<std::uint8_t>& out) {
  const std::size_t start = out.size();
  // Group 1: TimeStartup (bit 0), AngularRate (5), Accel (8), MagPres (10).
  std::uint16_t fields = (1u << 0) | (1u << 5) | (1u << 8) | (1u << 10);
  out.insert(out.end(), {kBinarySync, 0x01, static_cast<std::uint8_t>(fields),
                         static_cast<std::uint8_t>(fields >> 8)});
  std::uint8_t b[8];
  wire::put_u64_le(b, nanoseconds(s.t_s));
  out.insert(out.end(), b, b + 8);
  for (int i = 0; i < 3; ++i) append_f32_le(out, s.gyro_rad_s[i]);
  const Eigen::Vector3d accel = s.accel_m_s2.value_or(Eigen::Vector3d::Zero());
  for (int i = 0; i < 3; ++i) append_f32_le(out, accel[i]);
  const Eigen::Vector3d mag = s.mag_uT.value_or(Eigen::Vector3d::Zero()) / kMicroteslaPerGauss;
  for (int i = 0; i < 3; ++i) append_f32_le(out, mag[i]);
  append_f32_le(out, 0.0);  // temperature, °C: not in the sample
  append_f32_le(out, 0.0);  // pressure, kPa: not in the sample
  const std::uint16_t crc = crc16(out.data() + start + 1, out.size() - start - 1);
  out.push_back(static_cast<std::uint8_t>(crc >> 8));
  out.push_back(static_cast<std::uint8_t>(crc));
}
void encode_ascii_imu(const ImuSample& s, std::vector<std::uint8_t>& out) {
  const Eigen::Vector3d accel = s.accel_m_s2.value_or(Eigen::Vector3d::Zero());
  const Eigen::Vector3d mag = s.mag_uT.value_or(Eigen::Vector3d::Zero()) / kMicroteslaPerGauss;
  const Eigen::Vector3d& g = s.gyro_rad_s;
  // The fixed-point widths of the VN-100's own records, with more digits for the rates.
  char body[192];
  const int n = std::snprintf(body, sizeof body,
                              "VNIMU,%+08.4f,%+08.4f,%+08.4f,%+08.3f,%+08.3f,%+08.3f,%+09.6f,"
                              "%+09.6f,%+09.6f,%+05.1f,%+07.3f",
                              mag.x(), mag.y(), mag.z(), accel.x(), accel.y(), accel.z(), g.x(),
                              g.y(), g.z(), 25.0, 101.325);
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(body);
  char tail[8];
  const int m =
      std::snprintf(tail, sizeof tail, "*%02X\r\n", xor8(bytes, static_cast<std::size_t>(n)));
  out.push_back(kAsciiStart);
  out.insert(out.end(), bytes, bytes + n);
  out.insert(out.end(), tail, tail + m);
}
}  // namespace vectornav

namespace witmotion {
void encode_frames(const ImuSample& s, std::vector<std::uint8_t>& out) {
  const auto frame = [&out](std::uint8_t type, const Eigen::Vector3d& v, double full_scale) {
    const std::size_t start = out.size();
    out.insert(out.end(), {kHeader, type});
    for (int i = 0; i < 3; ++i) {
      const double counts = std::clamp(std::round(v[i] / full_scale * 32768.0), -32768.0, 32767.0);
      std::uint8_t b[2];
      wire::put_u16_le(b, static_cast<std::uint16_t>(static_cast<std::int16_t>(counts)));
      out.insert(out.end(), b, b + 2);
    }
    out.insert(out.end(), {0, 0});  // temperature: not in the sample
    unsigned sum = 0;
    for (std::size_t i = start; i < out.size(); ++i) sum += out[i];
    out.push_back(static_cast<std::uint8_t>(sum));
  };
  if (s.accel_m_s2) frame(kAccel, *s.accel_m_s2 / kStandardGravity, kAccelFullScaleG);
  frame(kGyro, s.gyro_rad_s / kDegToRad, kGyroFullScaleDegS);
}
}  // namespace witmotion

namespace {

class XsensEncoder final : public Encoder {
 public:
  void encode(const ImuSample& s, std::vector<std::uint8_t>& out) override {
    xsens::encode_mtdata2(s, counter_++, out);
  }

 private:
  std::uint16_t counter_ = 0;
};

template <void (*Function)(const ImuSample&, std::vector<std::uint8_t>&)>
class FunctionEncoder final : public Encoder {
 public:
  void encode(const ImuSample& s, std::vector<std::uint8_t>& out) override { Function(s, out); }
};

// Lines in the layout the ascii decoder reads back; values with 9 significant digits (MotionCal:
// integer counts, as its sketches print).
class AsciiEncoder final : public Encoder {
 public:
  explicit AsciiEncoder(std::string_view spec) : layout_(ascii::parse_layout(spec)) {}
  void encode(const ImuSample& s, std::vector<std::uint8_t>& out) override {
    const bool integers = layout_.prefix == "Raw:";
    out.insert(out.end(), layout_.prefix.begin(), layout_.prefix.end());
    for (std::size_t i = 0; i < layout_.count; ++i) {
      const ascii::Column& c = layout_.columns[i];
      double si = 0.0;
      switch (c.target) {
        case ascii::Column::time:
          si = s.t_s;
          break;
        case ascii::Column::gyro:
          si = s.gyro_rad_s[c.axis];
          break;
        case ascii::Column::accel:
          si = s.accel_m_s2 ? (*s.accel_m_s2)[c.axis] : 0.0;
          break;
        case ascii::Column::mag:
          si = s.mag_uT ? (*s.mag_uT)[c.axis] : 0.0;
          break;
        case ascii::Column::skip:
          break;
      }
      char buf[48];
      const double value = si / c.to_si;
      const int n = integers ? std::snprintf(buf, sizeof buf, "%.0f", std::round(value))
                             : std::snprintf(buf, sizeof buf, "%.9g", value);
      if (i > 0) out.push_back(',');
      out.insert(out.end(), buf, buf + n);
    }
    out.insert(out.end(), {'\r', '\n'});
  }

 private:
  ascii::Layout layout_;
};

}  // namespace

std::unique_ptr<Encoder> make_encoder(std::string_view protocol, const DecoderOptions& options) {
  if (protocol == xsens::Protocol::kName) return std::make_unique<XsensEncoder>();
  if (protocol == mip::Protocol::kName) {
    return std::make_unique<FunctionEncoder<mip::encode_sensor_data>>();
  }
  if (protocol == vectornav::Protocol::kName) {
    if (options.vectornav_ascii) {
      return std::make_unique<FunctionEncoder<vectornav::encode_ascii_imu>>();
    }
    return std::make_unique<FunctionEncoder<vectornav::encode_binary>>();
  }
  if (protocol == witmotion::Protocol::kName) {
    return std::make_unique<FunctionEncoder<witmotion::encode_frames>>();
  }
  if (protocol == ascii::Protocol::kName)
    return std::make_unique<AsciiEncoder>(options.ascii_columns);
  return nullptr;
}

}  // namespace imutrack
