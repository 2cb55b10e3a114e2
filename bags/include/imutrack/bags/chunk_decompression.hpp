// The compressions MCAP and ROS bag chunks use: none, zstd and lz4 (MCAP), bz2 and lz4 (bag),
// each through its Debian library (libzstd, liblz4's frame format, libbz2).
#pragma once

#include <cstdint>
#include <memory>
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

/// What decompress_chunk keeps from one chunk to the next: the output buffer's capacity and the
/// codecs' contexts, each made on first use (a zstd context is about 160 KB to set up, and an
/// lz4 one allocates its block buffers once).
class ChunkScratch {
 public:
  ChunkScratch();
  ~ChunkScratch();
  ChunkScratch(const ChunkScratch&) = delete;
  ChunkScratch& operator=(const ChunkScratch&) = delete;

  std::string bytes;
  struct Contexts;
  std::unique_ptr<Contexts> contexts;
};

/// compressed, decompressed by the named method, which must come to exactly uncompressed_size
/// bytes (both formats record it): a view of scratch.bytes, or of compressed itself when the
/// chunk is stored. Throws BadChunk.
std::string_view decompress_chunk(std::string_view compression, std::string_view compressed,
                                  std::uint64_t uncompressed_size, ChunkScratch& scratch);

}  // namespace imutrack::bags
