// Little-endian fields read off a span of bytes, each checked against the span's end: the one
// way the MCAP and bag readers take a record apart. A field that runs past the end throws
// CutRecord, which the reader turns into an IoError naming the file and the record's offset.
#pragma once

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>

namespace imutrack::bags {

/// A field runs past the end of its record (what names the field).
class CutRecord : public std::runtime_error {
 public:
  explicit CutRecord(const std::string& what) : std::runtime_error(what) {}
};

class ByteCursor {
 public:
  explicit ByteCursor(std::string_view bytes) : bytes_(bytes) {}

  template <typename T>
  T number(const char* field) {
    T value;
    std::memcpy(&value, take(sizeof(T), field).data(), sizeof(T));  // x86-64 and ARM: LE
    return value;
  }
  std::uint8_t u8(const char* field) { return number<std::uint8_t>(field); }
  std::uint16_t u16(const char* field) { return number<std::uint16_t>(field); }
  std::uint32_t u32(const char* field) { return number<std::uint32_t>(field); }
  std::uint64_t u64(const char* field) { return number<std::uint64_t>(field); }
  double f64(const char* field) { return number<double>(field); }

  /// n bytes as they are.
  std::string_view take(std::uint64_t n, const char* field) {
    if (n > bytes_.size() - at_) [[unlikely]] {
      cut(n, field);
    }
    const std::string_view part = bytes_.substr(at_, n);
    at_ += n;
    return part;
  }
  /// Bytes prefixed by their length as a uint32 (MCAP's strings, maps and arrays).
  std::string_view prefixed32(const char* field) { return take(u32(field), field); }
  /// Bytes prefixed by their length as a uint64.
  std::string_view prefixed64(const char* field) { return take(u64(field), field); }
  /// What is left.
  std::string_view rest() {
    const std::string_view part = bytes_.substr(at_);
    at_ = bytes_.size();
    return part;
  }

  bool empty() const { return at_ == bytes_.size(); }
  std::size_t offset() const { return at_; }

 private:
  [[noreturn]] [[gnu::cold]] [[gnu::noinline]] void cut(std::uint64_t n, const char* field) const {
    throw CutRecord(std::string(field) + ": " + std::to_string(n) + " bytes needed, " +
                    std::to_string(bytes_.size() - at_) + " left in the record");
  }

  std::string_view bytes_;
  std::size_t at_ = 0;
};

}  // namespace imutrack::bags
