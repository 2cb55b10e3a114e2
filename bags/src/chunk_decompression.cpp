#include "imutrack/bags/chunk_decompression.hpp"

#include <bzlib.h>
#include <lz4frame.h>
#include <zstd.h>

#include <memory>

namespace imutrack::bags {

namespace {

void zstd(std::string_view in, std::string& out) {
  const std::size_t n = ZSTD_decompress(out.data(), out.size(), in.data(), in.size());
  if (ZSTD_isError(n)) throw BadChunk(std::string("zstd: ") + ZSTD_getErrorName(n));
  if (n != out.size()) {
    throw BadChunk("zstd: " + std::to_string(n) + " bytes, the chunk says " +
                   std::to_string(out.size()));
  }
}

void lz4(std::string_view in, std::string& out) {
  LZ4F_dctx* raw = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&raw, LZ4F_VERSION))) {
    throw BadChunk("lz4: no decompression context");
  }
  const std::unique_ptr<LZ4F_dctx, decltype(&LZ4F_freeDecompressionContext)> context(
      raw, LZ4F_freeDecompressionContext);
  std::size_t read = 0, written = 0;
  while (read < in.size()) {
    std::size_t in_size = in.size() - read, out_size = out.size() - written;
    const std::size_t hint = LZ4F_decompress(context.get(), out.data() + written, &out_size,
                                             in.data() + read, &in_size, nullptr);
    if (LZ4F_isError(hint)) throw BadChunk(std::string("lz4: ") + LZ4F_getErrorName(hint));
    read += in_size;
    written += out_size;
    if (hint == 0) break;  // the frame's end
    if (in_size == 0 && out_size == 0) throw BadChunk("lz4: the frame is cut short");
  }
  if (written != out.size()) {
    throw BadChunk("lz4: " + std::to_string(written) + " bytes, the chunk says " +
                   std::to_string(out.size()));
  }
}

void bz2(std::string_view in, std::string& out) {
  auto size = static_cast<unsigned int>(out.size());
  const int rc = BZ2_bzBuffToBuffDecompress(out.data(), &size, const_cast<char*>(in.data()),
                                            static_cast<unsigned int>(in.size()), 0, 0);
  if (rc != BZ_OK) throw BadChunk("bz2: error " + std::to_string(rc));
  if (size != out.size()) {
    throw BadChunk("bz2: " + std::to_string(size) + " bytes, the chunk says " +
                   std::to_string(out.size()));
  }
}

}  // namespace

bool known_compression(std::string_view name) {
  return name.empty() || name == "none" || name == "zstd" || name == "lz4" || name == "bz2";
}

void decompress_chunk(std::string_view compression, std::string_view compressed,
                      std::uint64_t uncompressed_size, std::string& out) {
  // A size no chunk has is a corrupted length, not a reason to ask for terabytes.
  constexpr std::uint64_t kMaxChunkBytes = std::uint64_t{1} << 32;
  if (uncompressed_size > kMaxChunkBytes) {
    throw BadChunk("an uncompressed size of " + std::to_string(uncompressed_size) +
                   " bytes (at most 4 GiB)");
  }
  if (!known_compression(compression)) {
    throw BadChunk("an unknown compression \"" + std::string(compression) +
                   "\" (expected none, zstd, lz4 or bz2)");
  }
  if (compression.empty() || compression == "none") {
    if (compressed.size() != uncompressed_size) {
      throw BadChunk("stored: " + std::to_string(compressed.size()) + " bytes, the chunk says " +
                     std::to_string(uncompressed_size));
    }
    out.assign(compressed);
    return;
  }
  out.resize(uncompressed_size);
  if (compression == "zstd") {
    zstd(compressed, out);
  } else if (compression == "lz4") {
    lz4(compressed, out);
  } else {
    if (uncompressed_size > 0xFFFFFFFFu || compressed.size() > 0xFFFFFFFFu) {
      throw BadChunk("bz2: a chunk over 4 GiB");
    }
    bz2(compressed, out);
  }
}

}  // namespace imutrack::bags
