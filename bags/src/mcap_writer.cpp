#include "imutrack/bags/mcap_writer.hpp"

#include "byte_appender.hpp"
#include "imutrack/bags/chunk_compression.hpp"
#include "imutrack/bags/chunk_decompression.hpp"
#include "imutrack/logs/io_error.hpp"
#include "mcap_crc.hpp"

namespace imutrack::bags {

namespace {

std::string record(mcap::Opcode opcode, std::string_view body) {
  std::string r;
  r.reserve(mcap::kRecordPrefixBytes + body.size());
  ByteAppender(r).u8(static_cast<std::uint8_t>(opcode)).u64(body.size()).bytes(body);
  return r;
}

std::string string_map(const mcap::StringMap& map) {
  std::string entries;
  ByteAppender e(entries);
  for (const auto& [k, v] : map) e.prefixed32(k).prefixed32(v);
  return entries;
}

std::string count_map(const std::map<std::uint16_t, std::uint64_t>& map) {
  std::string entries;
  ByteAppender e(entries);
  for (const auto& [k, v] : map) e.u16(k).u64(v);
  return entries;
}

}  // namespace

McapWriter::McapWriter(OutputFile out, Options options)
    : out_(std::move(out)), options_(std::move(options)) {
  emit(mcap::kMagic);
  std::string header;
  ByteAppender(header).prefixed32(options_.profile).prefixed32(options_.library);
  emit_record(mcap::Opcode::header, header);
  chunk_.reserve(options_.chunk_bytes + 4096);
}

void McapWriter::emit(std::string_view bytes) {
  out_.write_all(bytes);
  data_crc_ = crc32_of(bytes, data_crc_);
  written_ += bytes.size();
}

void McapWriter::emit_record(mcap::Opcode opcode, std::string_view body) {
  emit(record(opcode, body));
}

std::uint16_t McapWriter::add_schema(std::string_view name, std::string_view encoding,
                                     std::string_view data) {
  const auto id = static_cast<std::uint16_t>(++schema_count_);
  std::string body;
  ByteAppender(body).u16(id).prefixed32(name).prefixed32(encoding).prefixed32(data);
  emit_record(mcap::Opcode::schema, body);
  schemas_ += record(mcap::Opcode::schema, body);
  return id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, std::string_view topic,
                                      std::string_view message_encoding,
                                      const mcap::StringMap& metadata) {
  const auto id = channel_count_++;
  std::string body;
  ByteAppender(body)
      .u16(id)
      .u16(schema_id)
      .prefixed32(topic)
      .prefixed32(message_encoding)
      .prefixed32(string_map(metadata));
  emit_record(mcap::Opcode::channel, body);
  channels_ += record(mcap::Opcode::channel, body);
  chunk_index_.resize(channel_count_);
  sequences_.resize(channel_count_);
  return id;
}

void McapWriter::write(std::uint16_t channel, std::uint64_t log_time_ns,
                       std::uint64_t publish_time_ns, std::string_view data) {
  if (chunk_.empty()) chunk_start_ns_ = log_time_ns;
  chunk_end_ns_ = log_time_ns;
  if (message_count_++ == 0) first_ns_ = log_time_ns;
  last_ns_ = log_time_ns;
  ++channel_message_counts_[channel];
  chunk_index_[channel].emplace_back(log_time_ns, chunk_.size());
  ByteAppender(chunk_)
      .u8(static_cast<std::uint8_t>(mcap::Opcode::message))
      .u64(2 + 4 + 8 + 8 + data.size())
      .u16(channel)
      .u32(sequences_[channel]++)
      .u64(log_time_ns)
      .u64(publish_time_ns)
      .bytes(data);
  if (chunk_.size() >= options_.chunk_bytes) flush_chunk();
}

void McapWriter::flush_chunk() {
  if (chunk_.empty()) return;
  compress_chunk(chunk_, compressed_);
  ChunkIndexEntry entry{chunk_start_ns_,    chunk_end_ns_, written_, 0, 0,
                        compressed_.size(), chunk_.size(), {}};
  std::string body;
  ByteAppender(body)
      .u64(chunk_start_ns_)
      .u64(chunk_end_ns_)
      .u64(chunk_.size())
      .u32(crc32_of(chunk_))
      .prefixed32(chunk_compression_written())
      .prefixed64(compressed_);
  emit_record(mcap::Opcode::chunk, body);
  entry.length = written_ - entry.offset;
  for (std::uint16_t c = 0; c < chunk_index_.size(); ++c) {
    if (chunk_index_[c].empty()) continue;
    std::string entries, index;
    ByteAppender e(entries);
    for (const auto& [t, offset] : chunk_index_[c]) e.u64(t).u64(offset);
    ByteAppender(index).u16(c).prefixed32(entries);
    entry.message_index_offsets[c] = written_;
    const std::uint64_t before = written_;
    emit_record(mcap::Opcode::message_index, index);
    entry.message_index_length += written_ - before;
    chunk_index_[c].clear();
  }
  chunks_.push_back(std::move(entry));
  chunk_.clear();
}

std::string McapWriter::statistics() const {
  std::string statistics;
  ByteAppender(statistics)
      .u64(message_count_)
      .u16(schema_count_)
      .u32(channel_count_)
      .u32(0)  // attachments
      .u32(0)  // metadata
      .u32(static_cast<std::uint32_t>(chunks_.size()))
      .u64(first_ns_)
      .u64(last_ns_)
      .prefixed32(count_map(channel_message_counts_));
  return record(mcap::Opcode::statistics, statistics);
}

std::string McapWriter::chunk_indexes() const {
  std::string chunk_indexes;
  for (const ChunkIndexEntry& c : chunks_) {
    std::string body;
    ByteAppender(body)
        .u64(c.start_ns)
        .u64(c.end_ns)
        .u64(c.offset)
        .u64(c.length)
        .prefixed32(count_map(c.message_index_offsets))
        .u64(c.message_index_length)
        .prefixed32(chunk_compression_written())
        .u64(c.compressed_size)
        .u64(c.uncompressed_size);
    chunk_indexes += record(mcap::Opcode::chunk_index, body);
  }
  return chunk_indexes;
}

void McapWriter::close() {
  if (closed_) return;
  closed_ = true;
  flush_chunk();
  std::string data_end;
  ByteAppender(data_end).u32(data_crc_);
  emit_record(mcap::Opcode::data_end, data_end);

  // The summary: schemas, channels, statistics and chunk indexes, each group's place in a
  // summary offset, for a reader that wants one group alone.
  const std::uint64_t summary_start = written_;
  std::string groups, offsets;
  const auto group = [&](mcap::Opcode opcode, const std::string& records) {
    if (records.empty()) return;
    std::string body;
    ByteAppender(body)
        .u8(static_cast<std::uint8_t>(opcode))
        .u64(summary_start + groups.size())
        .u64(records.size());
    offsets += record(mcap::Opcode::summary_offset, body);
    groups += records;
  };
  group(mcap::Opcode::schema, schemas_);
  group(mcap::Opcode::channel, channels_);
  group(mcap::Opcode::statistics, statistics());
  group(mcap::Opcode::chunk_index, chunk_indexes());
  const std::uint64_t summary_offset_start = summary_start + groups.size();

  std::string footer;
  ByteAppender(footer).u8(static_cast<std::uint8_t>(mcap::Opcode::footer)).u64(8 + 8 + 4);
  ByteAppender(footer).u64(summary_start).u64(summary_offset_start);
  const std::uint32_t summary_crc = crc32_of(footer, crc32_of(groups + offsets));
  ByteAppender(footer).u32(summary_crc);
  emit(groups);
  emit(offsets);
  emit(footer);
  emit(mcap::kMagic);
  out_.commit();
}

}  // namespace imutrack::bags
