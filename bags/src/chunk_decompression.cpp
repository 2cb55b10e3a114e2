#include "imutrack/bags/chunk_decompression.hpp"
#include "imutrack/logs/io_error.hpp"

#include <bzlib.h>
#include <lz4frame.h>
#include <xxhash.h>
#include <zstd.h>

#include <algorithm>
#include <cstring>
#include <memory>

namespace imutrack::bags {

namespace {

// Where a decompressor writes: a buffer that grows as it is filled, up to the size the chunk
// claims, so that a corrupted size costs no more memory than the data really decompresses to.
// One byte more than the claim is room for a decompressor to finish its frame (a checksum after
// the last byte) or to show that the chunk holds more.
class GrowingOutput {
 public:
  GrowingOutput(std::string& out, std::uint64_t claimed, std::size_t compressed)
      : out_(out), claimed_(claimed), limit_(claimed + 1) {
    constexpr std::uint64_t kFirstBytes = 1 << 16, kFirstRatio = 8;
    out_.resize(std::min(limit_, std::max(kFirstBytes, kFirstRatio * compressed)));
  }
  char* next() { return out_.data() + written_; }
  const char* data() const { return out_.data(); }
  std::size_t written() const { return written_; }
  std::size_t room() const { return out_.size() - written_; }
  void wrote(std::size_t n) { written_ += n; }
  /// More room, while under the claimed size.
  bool grow() {
    if (out_.size() >= limit_) return false;
    out_.resize(std::min<std::uint64_t>(limit_, 2 * out_.size()));
    return true;
  }
  /// More room or, at the claimed size, the error of a chunk that holds more.
  void grow_or_fail(const char* codec) {
    if (!grow()) {
      throw BadChunk(std::string(codec) + ": more than the " + std::to_string(claimed_) +
                     " bytes the chunk says");
    }
  }
  void finish(const char* codec) {
    if (written_ != claimed_) {
      throw BadChunk(std::string(codec) + ": " + std::to_string(written_) +
                     " bytes, the chunk says " + std::to_string(claimed_));
    }
    out_.resize(written_);
  }

 private:
  std::string& out_;
  std::uint64_t claimed_, limit_;
  std::size_t written_ = 0;
};

void zstd(ZSTD_DCtx* context, std::string_view in, GrowingOutput& out) {
  ZSTD_DCtx_reset(context, ZSTD_reset_session_only);
  ZSTD_inBuffer input{in.data(), in.size(), 0};
  for (;;) {
    if (out.room() == 0) out.grow_or_fail("zstd");
    ZSTD_outBuffer output{out.next(), out.room(), 0};
    const std::size_t hint = ZSTD_decompressStream(context, &output, &input);
    if (ZSTD_isError(hint)) throw BadChunk(std::string("zstd: ") + ZSTD_getErrorName(hint));
    out.wrote(output.pos);
    if (hint == 0 && input.pos == input.size) return;  // the last frame's end
    if (input.pos == input.size && output.pos < output.size) {
      throw BadChunk("zstd: the frame is cut short");
    }
  }
}

// A frame's content checksum (XXH32 of its content, seed 0, the frame's last 4 bytes) is
// checked here with libxxhash rather than by liblz4: Debian's liblz4 builds its copy of XXH32
// auto-vectorized for SSE2, at a quarter of libxxhash's speed (1.7 against 6.4 GB/s here), which
// made the check most of an lz4 bag's reading time.
void lz4(LZ4F_dctx* context, std::string_view in, GrowingOutput& out) {
  LZ4F_resetDecompressionContext(context);
  LZ4F_frameInfo_t frame{};
  std::size_t read = in.size();
  const std::size_t header = LZ4F_getFrameInfo(context, &frame, in.data(), &read);
  if (LZ4F_isError(header)) throw BadChunk(std::string("lz4: ") + LZ4F_getErrorName(header));
  LZ4F_decompressOptions_t options{};
  options.skipChecksums = 1;
  const std::size_t start = out.written();
  for (;;) {
    if (out.room() == 0) out.grow_or_fail("lz4");
    std::size_t in_size = in.size() - read, out_size = out.room();
    const std::size_t hint =
        LZ4F_decompress(context, out.next(), &out_size, in.data() + read, &in_size, &options);
    if (LZ4F_isError(hint)) throw BadChunk(std::string("lz4: ") + LZ4F_getErrorName(hint));
    read += in_size;
    out.wrote(out_size);
    if (hint == 0) break;  // the frame's end
    if (read == in.size() && out.room() > 0) throw BadChunk("lz4: the frame is cut short");
  }
  if (frame.contentChecksumFlag != LZ4F_contentChecksumEnabled) return;
  std::uint32_t stored;
  std::memcpy(&stored, in.data() + read - sizeof stored, sizeof stored);  // little-endian
  const std::uint32_t computed = XXH32(out.data() + start, out.written() - start, 0);
  if (computed != stored) {
    throw BadChunk("lz4: the frame's content checksum is " + std::to_string(computed) +
                   ", the frame says " + std::to_string(stored));
  }
}

void bz2(std::string_view in, GrowingOutput& out) {
  bz_stream stream{};
  if (BZ2_bzDecompressInit(&stream, 0, 0) != BZ_OK) throw BadChunk("bz2: no decompression state");
  const std::unique_ptr<bz_stream, decltype(&BZ2_bzDecompressEnd)> end(&stream,
                                                                       BZ2_bzDecompressEnd);
  stream.next_in = const_cast<char*>(in.data());
  stream.avail_in = static_cast<unsigned int>(in.size());
  for (;;) {
    if (out.room() == 0) out.grow_or_fail("bz2");
    const auto room = static_cast<unsigned int>(std::min<std::size_t>(out.room(), 1u << 30));
    stream.next_out = out.next();
    stream.avail_out = room;
    const int rc = BZ2_bzDecompress(&stream);
    out.wrote(room - stream.avail_out);
    if (rc == BZ_STREAM_END) return;
    if (rc != BZ_OK) throw BadChunk("bz2: error " + std::to_string(rc));
    if (stream.avail_in == 0 && stream.avail_out > 0)
      throw BadChunk("bz2: the stream is cut short");
  }
}

}  // namespace

struct ChunkScratch::Contexts {
  std::unique_ptr<ZSTD_DCtx, decltype(&ZSTD_freeDCtx)> zstd{nullptr, ZSTD_freeDCtx};
  std::unique_ptr<LZ4F_dctx, decltype(&LZ4F_freeDecompressionContext)> lz4{
      nullptr, LZ4F_freeDecompressionContext};

  ZSTD_DCtx* zstd_context() {
    if (!zstd) zstd.reset(ZSTD_createDCtx());
    if (!zstd) throw BadChunk("zstd: no decompression context");
    return zstd.get();
  }
  LZ4F_dctx* lz4_context() {
    if (!lz4) {
      LZ4F_dctx* raw = nullptr;
      if (LZ4F_isError(LZ4F_createDecompressionContext(&raw, LZ4F_VERSION))) {
        throw BadChunk("lz4: no decompression context");
      }
      lz4.reset(raw);
    }
    return lz4.get();
  }
};

ChunkScratch::ChunkScratch() : contexts(std::make_unique<Contexts>()) {}
ChunkScratch::~ChunkScratch() = default;

bool known_compression(std::string_view name) {
  return name.empty() || name == "none" || name == "zstd" || name == "lz4" || name == "bz2";
}

std::string_view decompress_chunk(std::string_view compression, std::string_view compressed,
                                  std::uint64_t uncompressed_size, ChunkScratch& scratch) {
  // A size no chunk has is a corrupted length, not a reason to ask for terabytes.
  constexpr std::uint64_t kMaxChunkBytes = std::uint64_t{1} << 32;
  if (uncompressed_size > kMaxChunkBytes) {
    throw BadChunk("an uncompressed size of " + std::to_string(uncompressed_size) +
                   " bytes (at most 4 GiB)");
  }
  if (!known_compression(compression)) {
    throw BadChunk("an unknown compression " + quote_field(compression) +
                   " (expected none, zstd, lz4 or bz2)");
  }
  if (compression.empty() || compression == "none") {
    if (compressed.size() != uncompressed_size) {
      throw BadChunk("stored: " + std::to_string(compressed.size()) + " bytes, the chunk says " +
                     std::to_string(uncompressed_size));
    }
    return compressed;
  }
  GrowingOutput output(scratch.bytes, uncompressed_size, compressed.size());
  if (compression == "zstd") {
    zstd(scratch.contexts->zstd_context(), compressed, output);
    output.finish("zstd");
  } else if (compression == "lz4") {
    lz4(scratch.contexts->lz4_context(), compressed, output);
    output.finish("lz4");
  } else {
    if (compressed.size() > 0xFFFFFFFFu) throw BadChunk("bz2: a chunk over 4 GiB");
    bz2(compressed, output);
    output.finish("bz2");
  }
  return scratch.bytes;
}

}  // namespace imutrack::bags
