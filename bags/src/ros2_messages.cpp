#include "imutrack/bags/ros2_messages.hpp"

#include <array>

#include "byte_appender.hpp"

namespace imutrack::bags::ros2 {

namespace {

const std::string kSeparator = std::string(80, '=') + "\n";

const std::string kHeaderDefinition = kSeparator +
                                      "MSG: std_msgs/Header\n"
                                      "builtin_interfaces/Time stamp\n"
                                      "string frame_id\n" +
                                      kSeparator +
                                      "MSG: builtin_interfaces/Time\n"
                                      "int32 sec\n"
                                      "uint32 nanosec\n";
const std::string kQuaternionDefinition = kSeparator +
                                          "MSG: geometry_msgs/Quaternion\n"
                                          "float64 x 0\n"
                                          "float64 y 0\n"
                                          "float64 z 0\n"
                                          "float64 w 1\n";
const std::string kVector3Definition = kSeparator +
                                       "MSG: geometry_msgs/Vector3\n"
                                       "float64 x\n"
                                       "float64 y\n"
                                       "float64 z\n";

// CDR: each number aligned to its size, counted from after the 4-byte encapsulation header.
class CdrMessage {
 public:
  explicit CdrMessage(std::string& out) : out_(out) {
    out_.assign("\x00\x01\x00\x00", 4);  // CDR_LE, no options
  }
  void align(std::size_t n) {
    const std::size_t past = (out_.size() - 4) % n;
    if (past) out_.append(n - past, '\0');
  }
  void header(const Header& h) {
    constexpr std::int64_t kNsPerS = 1'000'000'000;
    std::int64_t sec = h.stamp_ns / kNsPerS, nsec = h.stamp_ns % kNsPerS;
    if (nsec < 0) {
      nsec += kNsPerS;
      --sec;
    }
    align(4);
    ByteAppender(out_).number(static_cast<std::int32_t>(sec)).u32(static_cast<std::uint32_t>(nsec));
    ByteAppender(out_)
        .u32(static_cast<std::uint32_t>(h.frame_id.size() + 1))
        .bytes(h.frame_id)
        .u8(0);
  }
  template <std::size_t N>
  void doubles(const std::array<double, N>& v) {
    align(8);
    for (const double d : v) ByteAppender(out_).number(d);
  }

 private:
  std::string& out_;
};

std::array<double, 4> xyzw(const Eigen::Quaterniond& q) {
  return {q.x(), q.y(), q.z(), q.w()};
}
std::array<double, 3> xyz(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}
constexpr std::array<double, 9> kUnknownCovariance{};
constexpr std::array<double, 9> kNotGiven{-1.0};

}  // namespace

std::string schema_text(std::string_view type) {
  if (type == kQuaternionStamped) {
    return "std_msgs/Header header\ngeometry_msgs/Quaternion quaternion\n" + kHeaderDefinition +
           kQuaternionDefinition;
  }
  if (type == kImu) {
    return "std_msgs/Header header\n"
           "geometry_msgs/Quaternion orientation\n"
           "float64[9] orientation_covariance\n"
           "geometry_msgs/Vector3 angular_velocity\n"
           "float64[9] angular_velocity_covariance\n"
           "geometry_msgs/Vector3 linear_acceleration\n"
           "float64[9] linear_acceleration_covariance\n" +
           kHeaderDefinition + kQuaternionDefinition + kVector3Definition;
  }
  return "std_msgs/Header header\n"
         "geometry_msgs/Vector3 magnetic_field\n"
         "float64[9] magnetic_field_covariance\n" +
         kHeaderDefinition + kVector3Definition;
}

void encode_quaternion_stamped(const Header& header, const Eigen::Quaterniond& q,
                               std::string& out) {
  CdrMessage m(out);
  m.header(header);
  m.doubles(xyzw(q));
}

void encode_imu(const Header& header, const ImuFields& fields, std::string& out) {
  CdrMessage m(out);
  m.header(header);
  m.doubles(fields.orientation ? xyzw(*fields.orientation) : std::array<double, 4>{0, 0, 0, 1});
  m.doubles(fields.orientation ? kUnknownCovariance : kNotGiven);
  m.doubles(fields.angular_velocity_rad_s ? xyz(*fields.angular_velocity_rad_s)
                                          : std::array<double, 3>{});
  m.doubles(fields.angular_velocity_rad_s ? kUnknownCovariance : kNotGiven);
  m.doubles(fields.linear_acceleration_m_s2 ? xyz(*fields.linear_acceleration_m_s2)
                                            : std::array<double, 3>{});
  m.doubles(fields.linear_acceleration_m_s2 ? kUnknownCovariance : kNotGiven);
}

void encode_magnetic_field(const Header& header, const Eigen::Vector3d& field_T, std::string& out) {
  CdrMessage m(out);
  m.header(header);
  m.doubles(xyz(field_T));
  m.doubles(kUnknownCovariance);
}

}  // namespace imutrack::bags::ros2
