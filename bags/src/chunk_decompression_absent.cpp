// Built with IMUTRACK_BAG_COMPRESSION=OFF: stored chunks only.
#include <string>

#include "imutrack/bags/chunk_decompression.hpp"
#include "imutrack/logs/io_error.hpp"

namespace imutrack::bags {

struct ChunkScratch::Contexts {};
ChunkScratch::ChunkScratch() = default;
ChunkScratch::~ChunkScratch() = default;

bool known_compression(std::string_view name) {
  return name.empty() || name == "none";
}

std::string_view decompress_chunk(std::string_view compression, std::string_view compressed,
                                  std::uint64_t uncompressed_size, ChunkScratch& scratch) {
  if (!known_compression(compression)) {
    throw BadChunk("a " + quote_field(compression) +
                   " chunk: this imutrack was built without IMUTRACK_BAG_COMPRESSION");
  }
  if (compressed.size() != uncompressed_size) {
    throw BadChunk("stored: " + std::to_string(compressed.size()) + " bytes, the chunk says " +
                   std::to_string(uncompressed_size));
  }
  (void)scratch;
  return compressed;
}

}  // namespace imutrack::bags
