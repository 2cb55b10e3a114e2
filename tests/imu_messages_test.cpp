// decode_imu and decode_magnetic_field: one message serialized three ways (ROS 1, CDR
// little-endian, CDR big-endian), packed here by the serializations' rules, decodes to the same
// fields; REP 145's "absent" markers; a message cut short is CutRecord.
#include "imutrack/bags/imu_messages.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <string>

#include "imutrack/bags/byte_cursor.hpp"

namespace imutrack::bags {
namespace {

// A serialization's writer: ROS 1 packs little-endian; CDR aligns each number to its size from
// the end of the 4-byte encapsulation header, in the byte order the header names.
class Packer {
 public:
  Packer(MessageEncoding encoding, bool big_endian) : cdr_(encoding == MessageEncoding::cdr) {
    big_ = cdr_ && big_endian;
    if (cdr_) bytes_ = std::string{0, static_cast<char>(big_ ? 0 : 1), 0, 0};
  }
  template <typename T>
  void number(T value) {
    if (cdr_) {
      while ((bytes_.size() - 4) % sizeof(T) != 0) bytes_ += '\0';
    }
    char raw[sizeof(T)];
    std::memcpy(raw, &value, sizeof(T));
    if (big_) std::reverse(raw, raw + sizeof(T));
    bytes_.append(raw, sizeof(T));
  }
  void text(const std::string& s) {
    number<std::uint32_t>(static_cast<std::uint32_t>(s.size() + (cdr_ ? 1 : 0)));
    bytes_ += s;
    if (cdr_) bytes_ += '\0';  // CDR strings count and keep their NUL
  }
  void header(std::int32_t sec, std::uint32_t nsec) {
    if (!cdr_) number<std::uint32_t>(7);  // ROS 1's seq
    number(sec);
    number(nsec);
    text("imu_link");
  }
  const std::string& bytes() const { return bytes_; }

 private:
  bool cdr_, big_ = false;
  std::string bytes_;
};

// orientation (x, y, z, w), its covariance, angular_velocity, its covariance,
// linear_acceleration, its covariance.
std::array<double, 37> imu_fields(double orientation_cov0, double accel_cov0) {
  std::array<double, 37> v{};
  const double q[4] = {0.1, -0.2, 0.3, std::sqrt(1 - 0.14)};
  std::copy(q, q + 4, v.begin());
  v[4] = orientation_cov0;
  v[13] = 0.5, v[14] = -1.25, v[15] = 2e-3;
  v[25] = 0.01, v[26] = -0.02, v[27] = 9.81;
  v[28] = accel_cov0;
  return v;
}

std::string packed_imu(MessageEncoding encoding, bool big_endian, double orientation_cov0 = 0,
                       double accel_cov0 = 0) {
  Packer p(encoding, big_endian);
  p.header(1'700'000'000, 123'456'789);
  for (const double d : imu_fields(orientation_cov0, accel_cov0)) p.number(d);
  return p.bytes();
}

struct Serialization {
  MessageEncoding encoding;
  bool big_endian;
};
constexpr Serialization kSerializations[] = {
    {MessageEncoding::ros1, false}, {MessageEncoding::cdr, false}, {MessageEncoding::cdr, true}};

TEST(ImuMessages, AnImuDecodesAlikeFromEverySerialization) {
  for (const Serialization& s : kSerializations) {
    ImuMessage m;
    decode_imu(packed_imu(s.encoding, s.big_endian), s.encoding, m);
    EXPECT_EQ(m.stamp.ns, 1'700'000'000'123'456'789) << s.big_endian;
    EXPECT_EQ(m.orientation.w(), std::sqrt(1 - 0.14));
    EXPECT_EQ(m.orientation.x(), 0.1);
    EXPECT_EQ(m.orientation.z(), 0.3);
    EXPECT_TRUE(m.has_orientation);
    EXPECT_EQ(m.angular_velocity_rad_s, Eigen::Vector3d(0.5, -1.25, 2e-3));
    EXPECT_EQ(m.linear_acceleration_m_s2, Eigen::Vector3d(0.01, -0.02, 9.81));
    EXPECT_TRUE(m.has_linear_acceleration);
  }
}

TEST(ImuMessages, Rep145MarksAnAbsentOrientationOrAccelerometer) {
  for (const Serialization& s : kSerializations) {
    ImuMessage m;
    decode_imu(packed_imu(s.encoding, s.big_endian, -1.0, -1.0), s.encoding, m);
    EXPECT_FALSE(m.has_orientation);
    EXPECT_FALSE(m.has_linear_acceleration);
    EXPECT_EQ(m.angular_velocity_rad_s.y(), -1.25);
  }
}

TEST(ImuMessages, AMagneticFieldDecodesAlikeFromEverySerialization) {
  for (const Serialization& s : kSerializations) {
    Packer p(s.encoding, s.big_endian);
    p.header(1'700'000'001, 5);
    for (const double d : {2e-5, -1e-6, 4.5e-5}) p.number(d);
    MagneticFieldMessage m;
    decode_magnetic_field(p.bytes(), s.encoding, m);
    EXPECT_EQ(m.stamp.ns, 1'700'000'001'000'000'005);
    EXPECT_EQ(m.field_T, Eigen::Vector3d(2e-5, -1e-6, 4.5e-5));
  }
}

TEST(ImuMessages, AMessageCutShortNamesItsFields) {
  const std::string whole = packed_imu(MessageEncoding::cdr, true);
  ImuMessage m;
  try {
    decode_imu(whole.substr(0, whole.size() - 8), MessageEncoding::cdr, m);
    FAIL() << "no CutRecord";
  } catch (const CutRecord& e) {
    EXPECT_EQ(std::string(e.what()).find("orientation, angular_velocity"), 0u) << e.what();
  }
}

}  // namespace
}  // namespace imutrack::bags
