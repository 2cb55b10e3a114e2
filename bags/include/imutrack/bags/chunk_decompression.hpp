// The compressions MCAP and ROS bag chunks use: none, zstd and lz4 (MCAP), bz2 and lz4 (bag),
// each through its Debian library (libzstd, liblz4's frame format, libbz2).
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace imutrack::bags {

/// A chunk that does not decompress: the message says why, the reader adds where.
class BadChunk : public std::runtime_error {
 public:
  explicit BadChunk(const std::string& what) : std::runtime_error(what) {}
};

/// "" or "none" (stored), "zstd", "lz4", "bz2".
bool known_compression(std::string_view name);

/// compressed, decompressed by the named method, which must come to exactly uncompressed_size
/// bytes (both formats record it): a view of scratch, whose capacity is reused from call to call,
/// or of compressed itself when the chunk is stored. Throws BadChunk.
std::string_view decompress_chunk(std::string_view compression, std::string_view compressed,
                                  std::uint64_t uncompressed_size, std::string& scratch);

}  // namespace imutrack::bags
