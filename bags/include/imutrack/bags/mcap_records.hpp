// The records of an MCAP file (https://mcap.dev/spec, version 0), taken apart field by field.
// Byte fields are views into the record they came from: valid while it is.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace imutrack::bags::mcap {

/// The 8 bytes at the start and at the end of every MCAP file.
inline constexpr std::string_view kMagic{"\x89MCAP0\r\n", 8};
/// What comes before every record's body: its opcode (1 byte) and its length (8).
inline constexpr std::size_t kRecordPrefixBytes = 9;
/// A Footer record: its prefix, summary_start and summary_offset_start (u64), summary_crc (u32).
inline constexpr std::size_t kFooterRecordBytes = kRecordPrefixBytes + 20;

enum class Opcode : std::uint8_t {
  header = 0x01,
  footer = 0x02,
  schema = 0x03,
  channel = 0x04,
  message = 0x05,
  chunk = 0x06,
  message_index = 0x07,
  chunk_index = 0x08,
  attachment = 0x09,
  attachment_index = 0x0A,
  statistics = 0x0B,
  metadata = 0x0C,
  metadata_index = 0x0D,
  summary_offset = 0x0E,
  data_end = 0x0F,
};

using StringMap = std::map<std::string, std::string>;

struct Header {
  std::string_view profile, library;
};
struct Footer {
  std::uint64_t summary_start = 0, summary_offset_start = 0;
  std::uint32_t summary_crc = 0;
};
struct Schema {
  std::uint16_t id = 0;
  std::string_view name, encoding, data;
};
struct Channel {
  std::uint16_t id = 0, schema_id = 0;
  std::string_view topic, message_encoding;
  StringMap metadata;
};
struct Message {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0, publish_time_ns = 0;
  std::string_view data;
};
struct Chunk {
  std::uint64_t message_start_time_ns = 0, message_end_time_ns = 0, uncompressed_size = 0;
  std::uint32_t uncompressed_crc = 0;
  std::string_view compression, records;
};
struct MessageIndex {
  std::uint16_t channel_id = 0;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> records;  ///< (log time, offset)
};
struct ChunkIndex {
  std::uint64_t message_start_time_ns = 0, message_end_time_ns = 0, chunk_start_offset = 0,
                chunk_length = 0;
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;
  std::uint64_t message_index_length = 0;
  std::string_view compression;
  std::uint64_t compressed_size = 0, uncompressed_size = 0;
};
struct Attachment {
  std::uint64_t log_time_ns = 0, create_time_ns = 0;
  std::string_view name, media_type, data;
  std::uint32_t crc = 0;
};
struct AttachmentIndex {
  std::uint64_t offset = 0, length = 0, log_time_ns = 0, create_time_ns = 0, data_size = 0;
  std::string_view name, media_type;
};
struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0, attachment_count = 0, metadata_count = 0, chunk_count = 0;
  std::uint64_t message_start_time_ns = 0, message_end_time_ns = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};
struct Metadata {
  std::string_view name;
  StringMap metadata;
};
struct MetadataIndex {
  std::uint64_t offset = 0, length = 0;
  std::string_view name;
};
struct SummaryOffset {
  std::uint8_t group_opcode = 0;
  std::uint64_t group_start = 0, group_length = 0;
};
struct DataEnd {
  std::uint32_t data_section_crc = 0;
};
/// A record of an opcode the spec reserves but does not define: skipped.
struct Unknown {
  std::uint8_t opcode = 0;
};

using Record = std::variant<Header, Footer, Schema, Channel, Message, Chunk, MessageIndex,
                            ChunkIndex, Attachment, AttachmentIndex, Statistics, Metadata,
                            MetadataIndex, SummaryOffset, DataEnd, Unknown>;

/// The record of this opcode in body (the bytes after its opcode and length). Bytes past the
/// fields the spec defines are ignored, as it says. Throws CutRecord naming the field that does
/// not fit.
Record parse_record(std::uint8_t opcode, std::string_view body);

/// The fields of a Message record alone: the readers' per-message path.
Message parse_message(std::string_view body);

/// "Header", "Message", ...: the spec's name of the record.
const char* record_name(const Record& record);
/// The same by opcode; "record" for one the spec does not define.
const char* opcode_name(std::uint8_t opcode);

/// The Footer record's offset in a file that ends with one and the closing magic, as every
/// writer ends a file it closes; nullopt for one cut off before them.
std::optional<std::uint64_t> footer_offset(std::string_view file);

}  // namespace imutrack::bags::mcap
