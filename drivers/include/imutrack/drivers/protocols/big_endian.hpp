// Reading big-endian wire values (Xsens, MIP and VectorNav-CRC are all big-endian on the wire).
// Callers check lengths first; these read exactly the bytes they name.
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>

namespace imutrack::wire {

inline std::uint16_t u16_be(const std::uint8_t* p) {
  return static_cast<std::uint16_t>((p[0] << 8) | p[1]);
}
inline std::uint32_t u32_be(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         std::uint32_t{p[3]};
}
inline std::uint64_t u64_be(const std::uint8_t* p) {
  return (std::uint64_t{u32_be(p)} << 32) | u32_be(p + 4);
}
inline float f32_be(const std::uint8_t* p) {
  return std::bit_cast<float>(u32_be(p));
}
inline double f64_be(const std::uint8_t* p) {
  return std::bit_cast<double>(u64_be(p));
}

inline void put_u16_be(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v >> 8);
  p[1] = static_cast<std::uint8_t>(v);
}
inline void put_u32_be(std::uint8_t* p, std::uint32_t v) {
  put_u16_be(p, static_cast<std::uint16_t>(v >> 16));
  put_u16_be(p + 2, static_cast<std::uint16_t>(v));
}
inline void put_u64_be(std::uint8_t* p, std::uint64_t v) {
  put_u32_be(p, static_cast<std::uint32_t>(v >> 32));
  put_u32_be(p + 4, static_cast<std::uint32_t>(v));
}
inline void put_f32_be(std::uint8_t* p, float v) {
  put_u32_be(p, std::bit_cast<std::uint32_t>(v));
}

}  // namespace imutrack::wire
