// Reading little-endian wire values (VectorNav payloads, WitMotion frames).
#pragma once

#include <bit>
#include <cstdint>

namespace imutrack::wire {

inline std::uint16_t u16_le(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
inline std::int16_t i16_le(const std::uint8_t* p) {
  return static_cast<std::int16_t>(u16_le(p));
}
inline std::uint32_t u32_le(const std::uint8_t* p) {
  return std::uint32_t{p[0]} | (std::uint32_t{p[1]} << 8) | (std::uint32_t{p[2]} << 16) |
         (std::uint32_t{p[3]} << 24);
}
inline std::uint64_t u64_le(const std::uint8_t* p) {
  return std::uint64_t{u32_le(p)} | (std::uint64_t{u32_le(p + 4)} << 32);
}
inline float f32_le(const std::uint8_t* p) {
  return std::bit_cast<float>(u32_le(p));
}

inline void put_u16_le(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
inline void put_u32_le(std::uint8_t* p, std::uint32_t v) {
  put_u16_le(p, static_cast<std::uint16_t>(v));
  put_u16_le(p + 2, static_cast<std::uint16_t>(v >> 16));
}
inline void put_u64_le(std::uint8_t* p, std::uint64_t v) {
  put_u32_le(p, static_cast<std::uint32_t>(v));
  put_u32_le(p + 4, static_cast<std::uint32_t>(v >> 32));
}
inline void put_f32_le(std::uint8_t* p, float v) {
  put_u32_le(p, std::bit_cast<std::uint32_t>(v));
}

}  // namespace imutrack::wire
