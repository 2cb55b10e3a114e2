#include "imutrack/drivers/protocols/vectornav.hpp"

#include <algorithm>
#include <cstring>

#include "imutrack/drivers/protocols/little_endian.hpp"
#include "imutrack/logs/csv_numbers.hpp"

namespace imutrack::vectornav {

namespace {

constexpr std::size_t kGroup1Bytes[] = {8, 8, 8, 12, 16, 12, 24, 12, 12, 24, 20, 28, 2, 4, 8};
constexpr std::size_t kGroup3Bytes[] = {2, 12, 12, 12, 4, 4, 16, 12, 12, 12, 12, 2, 40};

// Group 1 fields used.
enum Common {
  kTimeStartup = 0,
  kQuaternion = 4,
  kAngularRate = 5,
  kAccel = 8,
  kImu = 9,
  kMagPres = 10
};
// Group 3 fields used.
enum Imu { kUncompGyro = 3, kImuMag = 8, kImuAccel = 9, kImuAngularRate = 10 };

Eigen::Vector3d vector_le(const std::uint8_t* p) {
  return {wire::f32_le(p), wire::f32_le(p + 4), wire::f32_le(p + 8)};
}

int hex_digit(std::uint8_t c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

// The ASCII sentence body between '$' and '*', and the checksum digits after '*'.
struct AsciiParts {
  std::string_view body;
  std::string_view checksum;
};

bool split_ascii(const std::uint8_t* frame, std::size_t n, AsciiParts& parts) {
  const std::string_view line(reinterpret_cast<const char*>(frame), n);
  const std::size_t star = line.rfind('*');
  if (star == std::string_view::npos) return false;
  std::size_t end = n;
  while (end > star && (line[end - 1] == '\n' || line[end - 1] == '\r')) --end;
  parts.body = line.substr(1, star - 1);
  parts.checksum = line.substr(star + 1, end - star - 1);
  return true;
}

FrameResult decode_ascii(const std::uint8_t* frame, std::size_t n, double host_time_s,
                         DeviceSample& out) {
  AsciiParts parts;
  split_ascii(frame, n, parts);
  std::string_view body = parts.body;
  const std::size_t comma = body.find(',');
  const std::string_view header = body.substr(0, comma);
  // Offsets of mag, accel and gyro (each 3 values) in each sentence, and its field count.
  std::size_t mag, expected;
  if (header == "VNYMR") {
    mag = 3, expected = 12;
  } else if (header == "VNIMU") {
    mag = 0, expected = 11;
  } else if (header == "VNQMR") {
    mag = 4, expected = 13;
  } else {
    return FrameResult::unknown;
  }
  double v[13];
  std::size_t count = 0;
  for (std::size_t start = comma; start != std::string_view::npos;) {
    const std::size_t next = body.find(',', start + 1);
    if (count == expected || !parse_number(body.substr(start + 1, next - start - 1), v[count++])) {
      return FrameResult::malformed;
    }
    start = next;
  }
  if (count != expected) return FrameResult::malformed;
  if (header == "VNQMR") out.orientation = Eigen::Quaterniond(v[3], v[0], v[1], v[2]);
  out.imu.t_s = host_time_s;
  out.imu.time_source = TimeSource::host;
  out.imu.mag_uT = Eigen::Vector3d(v[mag], v[mag + 1], v[mag + 2]) * kMicroteslaPerGauss;
  out.imu.accel_m_s2 = Eigen::Vector3d(v[mag + 3], v[mag + 4], v[mag + 5]);
  out.imu.gyro_rad_s = {v[mag + 6], v[mag + 7], v[mag + 8]};
  out.has_gyro = true;
  return FrameResult::sample;
}

FrameResult decode_binary(const std::uint8_t* frame, std::size_t n, double host_time_s,
                          DeviceSample& out) {
  const std::uint8_t groups = frame[1];
  std::uint16_t masks[2] = {0, 0};  // groups 1 and 3
  std::size_t pos = 2;
  if (groups & 0x01) masks[0] = wire::u16_le(frame + pos), pos += 2;
  if (groups & 0x04) masks[1] = wire::u16_le(frame + pos), pos += 2;
  out.imu.t_s = host_time_s;
  out.imu.time_source = TimeSource::host;
  std::optional<Eigen::Vector3d> gyro, accel;
  for (int g = 0; g < 2; ++g) {
    const int group = g == 0 ? 1 : 3;
    for (int bit = 0; bit < 15; ++bit) {
      if (!(masks[g] & (1u << bit))) continue;
      const std::uint8_t* f = frame + pos;
      pos += field_bytes(group, bit);
      if (pos > n - 2) return FrameResult::malformed;
      if (group == 1) {
        switch (bit) {
          case kTimeStartup:
            out.device_ticks = wire::u64_le(f);
            out.imu.t_s = static_cast<double>(*out.device_ticks) * 1e-9;
            out.imu.time_source = TimeSource::device;
            break;
          case kQuaternion:  // x, y, z, w on the wire
            out.orientation = Eigen::Quaterniond(wire::f32_le(f + 12), wire::f32_le(f),
                                                 wire::f32_le(f + 4), wire::f32_le(f + 8));
            break;
          case kAngularRate:
            gyro = vector_le(f);
            break;
          case kAccel:
            accel = vector_le(f);
            break;
          case kImu:  // uncompensated accel, then gyro: used only if nothing better came
            if (!accel) accel = vector_le(f);
            if (!gyro) gyro = vector_le(f + 12);
            break;
          case kMagPres:
            out.imu.mag_uT = vector_le(f) * kMicroteslaPerGauss;
            break;
          default:
            break;
        }
      } else {
        switch (bit) {
          case kImuAngularRate:
            gyro = vector_le(f);
            break;
          case kUncompGyro:
            if (!gyro) gyro = vector_le(f);
            break;
          case kImuAccel:
            accel = vector_le(f);
            break;
          case kImuMag:
            if (!out.imu.mag_uT) out.imu.mag_uT = vector_le(f) * kMicroteslaPerGauss;
            break;
          default:
            break;
        }
      }
    }
  }
  if (gyro) {
    out.imu.gyro_rad_s = *gyro;
    out.has_gyro = true;
  }
  if (accel) out.imu.accel_m_s2 = *accel;
  return FrameResult::sample;
}

}  // namespace

std::uint16_t crc16(const std::uint8_t* data, std::size_t n) {
  std::uint16_t crc = 0;
  for (std::size_t i = 0; i < n; ++i) {
    crc = static_cast<std::uint16_t>((crc >> 8) | (crc << 8));
    crc ^= data[i];
    crc ^= static_cast<std::uint16_t>((crc & 0xFF) >> 4);
    crc ^= static_cast<std::uint16_t>(crc << 12);
    crc ^= static_cast<std::uint16_t>((crc & 0xFF) << 5);
  }
  return crc;
}

std::uint8_t xor8(const std::uint8_t* data, std::size_t n) {
  std::uint8_t x = 0;
  for (std::size_t i = 0; i < n; ++i) x ^= data[i];
  return x;
}

std::size_t field_bytes(int group, int bit) {
  if (bit < 0) return 0;
  if (group == 1 && bit < 15) return kGroup1Bytes[bit];
  if (group == 3 && bit < 13) return kGroup3Bytes[bit];
  return 0;
}

const std::uint8_t* Protocol::find_sync(const std::uint8_t* p, const std::uint8_t* end) {
  return std::find_if(p, end, [](std::uint8_t b) { return b == kBinarySync || b == kAsciiStart; });
}

FrameLength Protocol::frame_length(const std::uint8_t* p, std::size_t available) const {
  if (p[0] == kAsciiStart) {
    const std::size_t scan = std::min(available, kMaxFrameBytes);
    const void* nl = std::memchr(p, '\n', scan);
    if (nl)
      return {FrameLength::complete,
              static_cast<std::size_t>(static_cast<const std::uint8_t*>(nl) - p) + 1};
    return available < kMaxFrameBytes ? FrameLength::more() : FrameLength::bad();
  }
  if (available < 2) return FrameLength::more();
  const std::uint8_t groups = p[1];
  // Only groups 1 and 3, and no extension byte: anything else cannot be sized.
  if (groups == 0 || (groups & ~0x05u) != 0) return FrameLength::no_sync();
  const std::size_t n_groups = static_cast<std::size_t>(std::popcount(groups));
  const std::size_t header = 2 + 2 * n_groups;
  if (available < header) return FrameLength::more();
  std::size_t payload = 0;
  std::size_t pos = 2;
  for (int group : {1, 3}) {
    if (!(groups & (1u << (group - 1)))) continue;
    const std::uint16_t mask = wire::u16_le(p + pos);
    pos += 2;
    if (mask == 0 || (mask & 0x8000u)) return FrameLength::no_sync();
    for (int bit = 0; bit < 15; ++bit) {
      if (!(mask & (1u << bit))) continue;
      const std::size_t size = field_bytes(group, bit);
      if (size == 0) return FrameLength::no_sync();
      payload += size;
    }
  }
  const std::size_t total = header + payload + 2;
  if (total > kMaxFrameBytes) return FrameLength::bad();
  return FrameLength::of(total, available);
}

bool Protocol::checksum_ok(const std::uint8_t* frame, std::size_t n) {
  if (frame[0] == kBinarySync) return crc16(frame + 1, n - 1) == 0;
  AsciiParts parts;
  if (!split_ascii(frame, n, parts)) return false;
  const auto* body = reinterpret_cast<const std::uint8_t*>(parts.body.data());
  unsigned expected = 0;
  for (char c : parts.checksum) {
    const int d = hex_digit(static_cast<std::uint8_t>(c));
    if (d < 0) return false;  // includes the "*XX" checksum bypass, which only commands may use
    expected = expected * 16 + static_cast<unsigned>(d);
  }
  if (parts.checksum.size() == 2) return xor8(body, parts.body.size()) == expected;
  if (parts.checksum.size() == 4) return crc16(body, parts.body.size()) == expected;
  return false;
}

FrameResult Protocol::decode(const std::uint8_t* frame, std::size_t n, double host_time_s,
                             DeviceSample& out) {
  return frame[0] == kBinarySync ? decode_binary(frame, n, host_time_s, out)
                                 : decode_ascii(frame, n, host_time_s, out);
}

}  // namespace imutrack::vectornav
