#include "imutrack/bags/imu_messages.hpp"

#include <bit>
#include <cstring>

#include "imutrack/bags/byte_cursor.hpp"

namespace imutrack::bags {

namespace {

// One reader for both serializations: ROS 1 packs its fields; CDR aligns each to its size,
// counted from the end of the encapsulation header, and may be big-endian.
class MessageFields {
 public:
  MessageFields(std::string_view data, MessageEncoding encoding) : cursor_(data) {
    if (encoding != MessageEncoding::cdr) return;
    aligned_ = true;
    const std::uint8_t kind_high = cursor_.u8("CDR encapsulation");
    const std::uint8_t kind_low = cursor_.u8("CDR encapsulation");
    cursor_.u16("CDR options");
    // 0x0000 CDR_BE, 0x0001 CDR_LE (ROS 2's default); the parameter lists and XCDR2 are not
    // what rosbag2 records for sensor_msgs.
    if (kind_high != 0 || kind_low > 1) {
      throw CutRecord("a CDR encapsulation of 0x" + hex(kind_high) + hex(kind_low) +
                      " (expected 0x0000 or 0x0001, plain CDR)");
    }
    big_endian_ = kind_low == 0;
    origin_ = cursor_.offset();
  }

  template <typename T>
  T number(const char* field) {
    align(sizeof(T));
    T value = cursor_.number<T>(field);
    if (big_endian_) value = swapped(value);
    return value;
  }
  double f64(const char* field) { return number<double>(field); }
  Eigen::Vector3d vector3(const char* field) {
    const double x = f64(field), y = f64(field);
    return {x, y, f64(field)};
  }
  void skip_string(const char* field) { cursor_.take(number<std::uint32_t>(field), field); }
  void skip_doubles(int n, const char* field) {
    align(8);
    cursor_.take(8 * static_cast<std::uint64_t>(n), field);
  }

  // std_msgs/Header: ROS 1 has a seq before the stamp; ROS 2 has none.
  Stamp header(MessageEncoding encoding) {
    if (encoding != MessageEncoding::cdr) number<std::uint32_t>("header seq");
    const auto sec = number<std::int32_t>("header stamp");
    const auto nsec = number<std::uint32_t>("header stamp");
    skip_string("header frame_id");
    const std::int64_t ns =
        encoding == MessageEncoding::cdr
            ? std::int64_t{sec} * 1'000'000'000 + nsec
            : std::int64_t{static_cast<std::uint32_t>(sec)} * 1'000'000'000 + nsec;
    return Stamp{ns};
  }

 private:
  static std::string hex(std::uint8_t b) {
    static constexpr char kDigits[] = "0123456789abcdef";
    return {kDigits[b >> 4], kDigits[b & 15]};
  }
  template <typename T>
  static T swapped(T value) {
    unsigned char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
    std::memcpy(&value, bytes, sizeof(T));
    return value;
  }
  void align(std::size_t size) {
    if (!aligned_) return;
    const std::size_t past = (cursor_.offset() - origin_) % size;
    if (past != 0) cursor_.take(size - past, "CDR padding");
  }

  ByteCursor cursor_;
  bool aligned_ = false, big_endian_ = false;
  std::size_t origin_ = 0;
};

}  // namespace

ImuMessageType imu_message_type(std::string_view type_name) {
  if (type_name == "sensor_msgs/Imu" || type_name == "sensor_msgs/msg/Imu") {
    return ImuMessageType::imu;
  }
  if (type_name == "sensor_msgs/MagneticField" || type_name == "sensor_msgs/msg/MagneticField") {
    return ImuMessageType::magnetic_field;
  }
  return ImuMessageType::other;
}

void decode_imu(std::string_view data, MessageEncoding encoding, ImuMessage& out) {
  MessageFields m(data, encoding);
  out.stamp = m.header(encoding);
  // geometry_msgs/Quaternion is x, y, z, w on the wire.
  const double x = m.f64("orientation"), y = m.f64("orientation"), z = m.f64("orientation");
  out.orientation = Eigen::Quaterniond(m.f64("orientation"), x, y, z);
  // A zero quaternion is a message whose publisher left the field as constructed.
  out.has_orientation =
      m.f64("orientation_covariance") != -1.0 && out.orientation.squaredNorm() > 0.5;
  m.skip_doubles(8, "orientation_covariance");
  out.angular_velocity_rad_s = m.vector3("angular_velocity");
  m.skip_doubles(9, "angular_velocity_covariance");
  out.linear_acceleration_m_s2 = m.vector3("linear_acceleration");
  out.has_linear_acceleration = m.f64("linear_acceleration_covariance") != -1.0;
}

void decode_magnetic_field(std::string_view data, MessageEncoding encoding,
                           MagneticFieldMessage& out) {
  MessageFields m(data, encoding);
  out.stamp = m.header(encoding);
  out.field_T = m.vector3("magnetic_field");
}

}  // namespace imutrack::bags
