#include "imutrack/bags/mcap_records.hpp"

#include "imutrack/bags/byte_cursor.hpp"

namespace imutrack::bags::mcap {

namespace {

StringMap string_map(ByteCursor& record, const char* field) {
  ByteCursor entries(record.prefixed32(field));
  StringMap map;
  while (!entries.empty()) {
    const std::string_view key = entries.prefixed32(field);
    map.emplace(key, entries.prefixed32(field));
  }
  return map;
}

std::map<std::uint16_t, std::uint64_t> offsets_by_channel(ByteCursor& record, const char* field) {
  ByteCursor entries(record.prefixed32(field));
  std::map<std::uint16_t, std::uint64_t> map;
  while (!entries.empty()) {
    const std::uint16_t channel = entries.u16(field);
    map.emplace(channel, entries.u64(field));
  }
  return map;
}

Schema schema(ByteCursor c) {
  Schema r;
  r.id = c.u16("schema id");
  r.name = c.prefixed32("schema name");
  r.encoding = c.prefixed32("schema encoding");
  r.data = c.prefixed32("schema data");
  return r;
}

Channel channel(ByteCursor c) {
  Channel r;
  r.id = c.u16("channel id");
  r.schema_id = c.u16("channel schema_id");
  r.topic = c.prefixed32("channel topic");
  r.message_encoding = c.prefixed32("channel message_encoding");
  r.metadata = string_map(c, "channel metadata");
  return r;
}

Chunk chunk(ByteCursor c) {
  Chunk r;
  r.message_start_time_ns = c.u64("chunk message_start_time");
  r.message_end_time_ns = c.u64("chunk message_end_time");
  r.uncompressed_size = c.u64("chunk uncompressed_size");
  r.uncompressed_crc = c.u32("chunk uncompressed_crc");
  r.compression = c.prefixed32("chunk compression");
  r.records = c.prefixed64("chunk records");
  return r;
}

MessageIndex message_index(ByteCursor c) {
  MessageIndex r;
  r.channel_id = c.u16("message index channel_id");
  ByteCursor entries(c.prefixed32("message index records"));
  while (!entries.empty()) {
    const std::uint64_t time = entries.u64("message index records");
    r.records.emplace_back(time, entries.u64("message index records"));
  }
  return r;
}

ChunkIndex chunk_index(ByteCursor c) {
  ChunkIndex r;
  r.message_start_time_ns = c.u64("chunk index message_start_time");
  r.message_end_time_ns = c.u64("chunk index message_end_time");
  r.chunk_start_offset = c.u64("chunk index chunk_start_offset");
  r.chunk_length = c.u64("chunk index chunk_length");
  r.message_index_offsets = offsets_by_channel(c, "chunk index message_index_offsets");
  r.message_index_length = c.u64("chunk index message_index_length");
  r.compression = c.prefixed32("chunk index compression");
  r.compressed_size = c.u64("chunk index compressed_size");
  r.uncompressed_size = c.u64("chunk index uncompressed_size");
  return r;
}

Attachment attachment(ByteCursor c) {
  Attachment r;
  r.log_time_ns = c.u64("attachment log_time");
  r.create_time_ns = c.u64("attachment create_time");
  r.name = c.prefixed32("attachment name");
  r.media_type = c.prefixed32("attachment media_type");
  r.data = c.prefixed64("attachment data");
  r.crc = c.u32("attachment crc");
  return r;
}

AttachmentIndex attachment_index(ByteCursor c) {
  AttachmentIndex r;
  r.offset = c.u64("attachment index offset");
  r.length = c.u64("attachment index length");
  r.log_time_ns = c.u64("attachment index log_time");
  r.create_time_ns = c.u64("attachment index create_time");
  r.data_size = c.u64("attachment index data_size");
  r.name = c.prefixed32("attachment index name");
  r.media_type = c.prefixed32("attachment index media_type");
  return r;
}

Statistics statistics(ByteCursor c) {
  Statistics r;
  r.message_count = c.u64("statistics message_count");
  r.schema_count = c.u16("statistics schema_count");
  r.channel_count = c.u32("statistics channel_count");
  r.attachment_count = c.u32("statistics attachment_count");
  r.metadata_count = c.u32("statistics metadata_count");
  r.chunk_count = c.u32("statistics chunk_count");
  r.message_start_time_ns = c.u64("statistics message_start_time");
  r.message_end_time_ns = c.u64("statistics message_end_time");
  r.channel_message_counts = offsets_by_channel(c, "statistics channel_message_counts");
  return r;
}

Record small_record(Opcode opcode, ByteCursor c) {
  switch (opcode) {
    case Opcode::header: {
      Header r;
      r.profile = c.prefixed32("header profile");
      r.library = c.prefixed32("header library");
      return r;
    }
    case Opcode::footer: {
      Footer r;
      r.summary_start = c.u64("footer summary_start");
      r.summary_offset_start = c.u64("footer summary_offset_start");
      r.summary_crc = c.u32("footer summary_crc");
      return r;
    }
    case Opcode::metadata: {
      Metadata r;
      r.name = c.prefixed32("metadata name");
      r.metadata = string_map(c, "metadata metadata");
      return r;
    }
    case Opcode::metadata_index: {
      MetadataIndex r;
      r.offset = c.u64("metadata index offset");
      r.length = c.u64("metadata index length");
      r.name = c.prefixed32("metadata index name");
      return r;
    }
    case Opcode::summary_offset: {
      SummaryOffset r;
      r.group_opcode = c.u8("summary offset group_opcode");
      r.group_start = c.u64("summary offset group_start");
      r.group_length = c.u64("summary offset group_length");
      return r;
    }
    case Opcode::data_end:
      return DataEnd{c.u32("data end data_section_crc")};
    default:
      return Unknown{static_cast<std::uint8_t>(opcode)};
  }
}

}  // namespace

Message parse_message(std::string_view body) {
  ByteCursor c(body);
  Message r;
  r.channel_id = c.u16("message channel_id");
  r.sequence = c.u32("message sequence");
  r.log_time_ns = c.u64("message log_time");
  r.publish_time_ns = c.u64("message publish_time");
  r.data = c.rest();
  return r;
}

Record parse_record(std::uint8_t opcode, std::string_view body) {
  const ByteCursor c(body);
  switch (static_cast<Opcode>(opcode)) {
    case Opcode::schema:
      return schema(c);
    case Opcode::channel:
      return channel(c);
    case Opcode::message:
      return parse_message(body);
    case Opcode::chunk:
      return chunk(c);
    case Opcode::message_index:
      return message_index(c);
    case Opcode::chunk_index:
      return chunk_index(c);
    case Opcode::attachment:
      return attachment(c);
    case Opcode::attachment_index:
      return attachment_index(c);
    case Opcode::statistics:
      return statistics(c);
    default:
      return small_record(static_cast<Opcode>(opcode), c);
  }
}

std::optional<std::uint64_t> footer_offset(std::string_view file) {
  if (file.size() < 2 * kMagic.size() + kFooterRecordBytes || !file.ends_with(kMagic)) {
    return std::nullopt;
  }
  const std::uint64_t at = file.size() - kMagic.size() - kFooterRecordBytes;
  if (file[at] != static_cast<char>(Opcode::footer)) return std::nullopt;
  return at;
}

const char* opcode_name(std::uint8_t opcode) {
  static constexpr const char* kNames[] = {
      "record",   "Header",        "Footer",        "Schema",     "Channel",         "Message",
      "Chunk",    "MessageIndex",  "ChunkIndex",    "Attachment", "AttachmentIndex", "Statistics",
      "Metadata", "MetadataIndex", "SummaryOffset", "DataEnd"};
  return opcode < std::size(kNames) ? kNames[opcode] : "record";
}

const char* record_name(const Record& record) {
  // The alternatives are in opcode order, from Header (1); Unknown is last.
  if (std::holds_alternative<Unknown>(record)) return "Unknown";
  return opcode_name(static_cast<std::uint8_t>(record.index() + 1));
}

}  // namespace imutrack::bags::mcap
