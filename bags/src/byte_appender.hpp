// Little-endian fields appended to a byte string: how the MCAP writer and the ROS 2 message
// encoder build records and messages, the inverse of ByteCursor.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

namespace imutrack::bags {

class ByteAppender {
 public:
  explicit ByteAppender(std::string& out) : out_(out) {}

  template <typename T>
  ByteAppender& number(T value) {
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));  // x86-64 and ARM: little-endian
    out_.append(bytes, sizeof(T));
    return *this;
  }
  ByteAppender& u8(std::uint8_t v) { return number(v); }
  ByteAppender& u16(std::uint16_t v) { return number(v); }
  ByteAppender& u32(std::uint32_t v) { return number(v); }
  ByteAppender& u64(std::uint64_t v) { return number(v); }
  ByteAppender& bytes(std::string_view b) {
    out_.append(b);
    return *this;
  }
  /// Prefixed by its length as a uint32 (MCAP's strings, maps, arrays).
  ByteAppender& prefixed32(std::string_view b) {
    u32(static_cast<std::uint32_t>(b.size()));
    return bytes(b);
  }
  ByteAppender& prefixed64(std::string_view b) {
    u64(b.size());
    return bytes(b);
  }

 private:
  std::string& out_;
};

}  // namespace imutrack::bags
