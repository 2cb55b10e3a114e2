#include "imutrack/bags/imu_messages.hpp"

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
  /// n float64 fields in a row (one bounds check: they are contiguous in both serializations),
  /// to be read by double_at.
  std::string_view doubles(std::size_t n, const char* fields) {
    align(8);
    return cursor_.take(8 * n, fields);
  }
  /// The i-th float64 of a span doubles() gave.
  double double_at(std::string_view span, std::size_t i) const {
    double value;
    std::memcpy(&value, span.data() + 8 * i, 8);
    return big_endian_ ? swapped(value) : value;
  }
  void skip_string(const char* field) { cursor_.take(number<std::uint32_t>(field), field); }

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
  // orientation (x, y, z, w on the wire), angular_velocity and linear_acceleration, each with
  // its 3x3 covariance after it.
  constexpr std::size_t kOrientation = 0, kOrientationCovariance = 4, kRate = 13,
                        kAcceleration = 25, kAccelerationCovariance = 28, kDoubles = 37;
  const std::string_view v = m.doubles(
      kDoubles, "orientation, angular_velocity, linear_acceleration and their covariances");
  const auto at = [&](std::size_t i) { return m.double_at(v, i); };
  out.orientation = Eigen::Quaterniond(at(kOrientation + 3), at(kOrientation), at(kOrientation + 1),
                                       at(kOrientation + 2));
  // A zero quaternion is a message whose publisher left the field as constructed.
  out.has_orientation = at(kOrientationCovariance) != -1.0 && out.orientation.squaredNorm() > 0.5;
  out.angular_velocity_rad_s = {at(kRate), at(kRate + 1), at(kRate + 2)};
  out.linear_acceleration_m_s2 = {at(kAcceleration), at(kAcceleration + 1), at(kAcceleration + 2)};
  out.has_linear_acceleration = at(kAccelerationCovariance) != -1.0;
}

void decode_magnetic_field(std::string_view data, MessageEncoding encoding,
                           MagneticFieldMessage& out) {
  MessageFields m(data, encoding);
  out.stamp = m.header(encoding);
  const std::string_view v = m.doubles(3, "magnetic_field");
  out.field_T = {m.double_at(v, 0), m.double_at(v, 1), m.double_at(v, 2)};
}

}  // namespace imutrack::bags
