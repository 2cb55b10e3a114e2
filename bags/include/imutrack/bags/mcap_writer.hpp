// Writes an MCAP file (https://mcap.dev/spec): the header, the schemas and channels as they are
// added, the messages in chunks (zstd when built with IMUTRACK_BAG_COMPRESSION, else stored),
// each chunk followed by its message indexes; then, on close(), the data end, a summary
// (schemas, channels, statistics, chunk indexes) with its summary offsets, the footer and the
// closing magic, every CRC filled in. What Foxglove, PlotJuggler and `ros2 bag` open indexed.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "imutrack/bags/mcap_records.hpp"
#include "imutrack/logs/output_file.hpp"

namespace imutrack::bags {

class McapWriter {
 public:
  struct Options {
    std::string profile = "ros2";  ///< the Header's profile
    std::string library;           ///< the Header's library: who wrote the file
    /// Messages' bytes per chunk before it is written (its uncompressed size).
    std::size_t chunk_bytes = std::size_t{1} << 20;
  };

  McapWriter(OutputFile out, Options options);

  /// A schema (its id, from 1), written at once.
  std::uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view data);
  /// A channel (its id, from 0) of a schema added before, written at once.
  std::uint16_t add_channel(std::uint16_t schema_id, std::string_view topic,
                            std::string_view message_encoding,
                            const mcap::StringMap& metadata = {});
  /// One message, in log-time order. Throws IoError when a chunk cannot be written.
  void write(std::uint16_t channel, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
             std::string_view data);
  /// Writes the open chunk now, however small: a recording's messages reach the disk as it
  /// flushes. Throws IoError.
  void flush() { flush_chunk(); }
  /// Writes the last chunk, the summary and the footer, and commits the file.
  void close();

  const std::string& path() const { return out_.path(); }

 private:
  struct ChunkIndexEntry {
    std::uint64_t start_ns, end_ns, offset, length, message_index_length, compressed_size,
        uncompressed_size;
    std::map<std::uint16_t, std::uint64_t> message_index_offsets;
  };
  void emit(std::string_view bytes);
  void emit_record(mcap::Opcode opcode, std::string_view body);
  void flush_chunk();
  std::string statistics() const;     // the Statistics record
  std::string chunk_indexes() const;  // a ChunkIndex record per chunk

  OutputFile out_;
  Options options_;
  std::uint64_t written_ = 0;
  std::uint32_t data_crc_ = 0;
  std::string schemas_, channels_;  // their records again, for the summary
  std::uint16_t schema_count_ = 0, channel_count_ = 0;
  std::string chunk_;  // the open chunk's records
  std::string compressed_;
  std::vector<std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;  // by channel
  std::uint64_t chunk_start_ns_ = 0, chunk_end_ns_ = 0;
  std::vector<ChunkIndexEntry> chunks_;
  std::uint64_t message_count_ = 0, first_ns_ = 0, last_ns_ = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts_;
  std::vector<std::uint32_t> sequences_;
  bool closed_ = false;
};

}  // namespace imutrack::bags
