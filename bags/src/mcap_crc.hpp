// MCAP's CRC-32 (the zlib polynomial), over bytes or continued over more: what the reader checks
// and the writer fills in.
#pragma once

#include <zlib.h>

#include <cstdint>
#include <string_view>

namespace imutrack::bags {

/// The CRC-32 of bytes after the bytes crc was computed over (0: none before).
inline std::uint32_t crc32_of(std::string_view bytes, std::uint32_t crc = 0) {
  return static_cast<std::uint32_t>(
      crc32_z(crc, reinterpret_cast<const Bytef*>(bytes.data()), bytes.size()));
}

}  // namespace imutrack::bags
