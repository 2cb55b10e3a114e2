#include "imutrack/bags/chunk_compression.hpp"

#include <zstd.h>

#include "imutrack/bags/chunk_decompression.hpp"

namespace imutrack::bags {

namespace {
// Fast enough to keep up with a replay's writer (hundreds of MB/s), and a fifth of the size of
// the stored messages on an IMU's: ROS's own default level is 1 too.
constexpr int kZstdLevel = 1;
}  // namespace

std::string_view chunk_compression_written() {
  return "zstd";
}

void compress_chunk(std::string_view records, std::string& out) {
  out.resize(ZSTD_compressBound(records.size()));
  const std::size_t n =
      ZSTD_compress(out.data(), out.size(), records.data(), records.size(), kZstdLevel);
  if (ZSTD_isError(n)) throw BadChunk(std::string("zstd: ") + ZSTD_getErrorName(n));
  out.resize(n);
}

}  // namespace imutrack::bags
