#include "imutrack/drivers/protocols/xsens_mtdata2.hpp"

#include <cstring>

#include "imutrack/drivers/protocols/big_endian.hpp"

namespace imutrack::xsens {

namespace {

// Number formats, XDI bits 0-1.
enum Precision { kFloat32 = 0, kFixed1220 = 1, kFixed1632 = 2, kFloat64 = 3 };

std::size_t value_bytes(unsigned precision) {
  switch (precision) {
    case kFloat32:
    case kFixed1220:
      return 4;
    case kFixed1632:
      return 6;
    default:
      return 8;
  }
}

double read_value(const std::uint8_t* p, unsigned precision) {
  switch (precision) {
    case kFloat32:
      return wire::f32_be(p);
    case kFixed1220:
      return static_cast<std::int32_t>(wire::u32_be(p)) / 1048576.0;  // 2^20
    case kFixed1632: {
      // 4-byte fraction, then a 2-byte signed integer part.
      const auto integer = static_cast<std::int16_t>(wire::u16_be(p + 4));
      const std::int64_t fixed = (std::int64_t{integer} * 4294967296LL) + wire::u32_be(p);
      return static_cast<double>(fixed) / 4294967296.0;  // 2^32
    }
    default:
      return wire::f64_be(p);
  }
}

// Reads `count` values of the packet's format into out; false if the size does not fit.
template <int Count>
bool read_values(const std::uint8_t* p, std::size_t size, unsigned precision,
                 double (&out)[Count]) {
  const std::size_t each = value_bytes(precision);
  if (size != each * Count) return false;
  for (int i = 0; i < Count; ++i) out[i] = read_value(p + i * each, precision);
  return true;
}

}  // namespace

std::uint8_t checksum_for(const std::uint8_t* from_bid, std::size_t n) {
  unsigned sum = 0;
  for (std::size_t i = 0; i < n; ++i) sum += from_bid[i];
  return static_cast<std::uint8_t>(0x100 - (sum & 0xFF));
}

const std::uint8_t* Protocol::find_sync(const std::uint8_t* p, const std::uint8_t* end) {
  const void* found = std::memchr(p, kPreamble, static_cast<std::size_t>(end - p));
  return found ? static_cast<const std::uint8_t*>(found) : end;
}

FrameLength Protocol::frame_length(const std::uint8_t* p, std::size_t available) const {
  if (available < 2) return FrameLength::more();
  if (p[1] != kBusMaster) return FrameLength::no_sync();
  if (available < 4) return FrameLength::more();
  if (p[3] != 0xFF) return FrameLength::of(4 + std::size_t{p[3]} + 1, available);
  if (available < 6) return FrameLength::more();
  const std::size_t payload = wire::u16_be(p + 4);
  if (payload > kMaxPayloadBytes) return FrameLength::bad();
  return FrameLength::of(6 + payload + 1, available);
}

bool Protocol::checksum_ok(const std::uint8_t* frame, std::size_t n) {
  unsigned sum = 0;
  for (std::size_t i = 1; i < n; ++i) sum += frame[i];
  return (sum & 0xFF) == 0;
}

FrameResult Protocol::decode(const std::uint8_t* frame, std::size_t n, double host_time_s,
                             DeviceSample& out) {
  if (frame[2] != kMidMtData2) return FrameResult::unknown;
  const std::size_t header = frame[3] == 0xFF ? 6 : 4;
  const std::uint8_t* p = frame + header;
  const std::uint8_t* const end = frame + n - 1;  // before the checksum

  out.imu.t_s = host_time_s;
  out.imu.time_source = TimeSource::host;
  while (p < end) {
    if (end - p < 3) return FrameResult::malformed;
    const std::uint16_t xdi = wire::u16_be(p);
    const std::size_t size = p[2];
    const std::uint8_t* value = p + 3;
    if (static_cast<std::size_t>(end - value) < size) return FrameResult::malformed;
    p = value + size;

    const unsigned precision = xdi & 0x3u;
    double v[4];
    switch (static_cast<std::uint16_t>(xdi & 0xFFF0u)) {
      case kPacketCounter:
        if (size == 2) out.packet_counter = packet_counter_.unwrap(wire::u16_be(value));
        break;
      case kSampleTimeFine:
        if (size == 4) {
          const std::uint64_t ticks = sample_time_fine_.unwrap(wire::u32_be(value));
          out.device_ticks = ticks;
          out.imu.t_s = static_cast<double>(ticks) / kSampleTimeFineHz;
          out.imu.time_source = TimeSource::device;
        }
        break;
      case kRateOfTurn:
        if (double w[3]; read_values(value, size, precision, w)) {
          out.imu.gyro_rad_s = {w[0], w[1], w[2]};
          out.has_gyro = true;
        }
        break;
      case kAcceleration:
        if (double a[3]; read_values(value, size, precision, a)) {
          out.imu.accel_m_s2 = Eigen::Vector3d(a[0], a[1], a[2]);
        }
        break;
      case kMagneticField:
        if (double m[3]; read_values(value, size, precision, m)) {
          out.imu.mag_uT = Eigen::Vector3d(m[0], m[1], m[2]);  // arbitrary units: kMagUnit
        }
        break;
      case kDeltaV:
        if (double d[3]; read_values(value, size, precision, d)) {
          out.delta_v_m_s = Eigen::Vector3d(d[0], d[1], d[2]);
        }
        break;
      case kDeltaQ:
        if (read_values(value, size, precision, v)) {
          out.delta_q = Eigen::Quaterniond(v[0], v[1], v[2], v[3]);
        }
        break;
      case kQuaternion:
        if (read_values(value, size, precision, v)) {
          out.orientation = Eigen::Quaterniond(v[0], v[1], v[2], v[3]);
        }
        break;
      default:
        break;  // other packets (UTC, status, Euler, temperature, ...) are not used
    }
  }
  return FrameResult::sample;
}

}  // namespace imutrack::xsens
