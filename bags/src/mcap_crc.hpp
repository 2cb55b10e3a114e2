// MCAP's CRC-32 (the zlib polynomial), over bytes or continued over more: what the reader checks
// and the writer fills in. libdeflate's: it folds with PCLMULQDQ where the CPU has it, at 2.6
// times the speed of zlib's on a chunk in the cache, and a reader computes one over every byte
// of a file's records.
#pragma once

#include <libdeflate.h>

#include <cstdint>
#include <string_view>

namespace imutrack::bags {

/// The CRC-32 of bytes after the bytes crc was computed over (0: none before).
inline std::uint32_t crc32_of(std::string_view bytes, std::uint32_t crc = 0) {
  return libdeflate_crc32(crc, bytes.data(), bytes.size());
}

}  // namespace imutrack::bags
