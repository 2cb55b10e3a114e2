// MCAP's CRC-32 (the zlib polynomial), over bytes or continued over more: what the reader checks
// and the writer fills in. libdeflate's: it folds with PCLMULQDQ where the CPU has it, at 2.6
// times the speed of zlib's on a chunk in the cache, and a reader computes one over every byte
// of a file's records.
#pragma once

#include <libdeflate.h>

#include <cstdint>
#include <string_view>

#include "imutrack/bags/mcap_records.hpp"

namespace imutrack::bags {

/// The CRC-32 of bytes after the bytes crc was computed over (0: none before).
inline std::uint32_t crc32_of(std::string_view bytes, std::uint32_t crc = 0) {
  return libdeflate_crc32(crc, bytes.data(), bytes.size());
}

/// What a Footer at footer_at holds as the summary's CRC: that of the bytes from from (the
/// summary's start, or the footer's in a file without one) to its summary_offset_start field,
/// inclusive. from <= footer_at.
inline std::uint32_t summary_crc_of(std::string_view file, std::uint64_t from,
                                    std::uint64_t footer_at) {
  constexpr std::uint64_t kFooterBytesCovered = mcap::kRecordPrefixBytes + 16;
  return crc32_of(file.substr(from, footer_at + kFooterBytesCovered - from));
}

}  // namespace imutrack::bags
