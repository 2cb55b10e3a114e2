// The parts of a bag 2.0 record's header (http://wiki.ros.org/Bags/Format/2.0): its "op", and
// its fields, each "name=value" prefixed by its length; the record itself. The reader and the
// index use them.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "imutrack/bags/byte_cursor.hpp"

namespace imutrack::bags {

// The record kinds of bag format 2.0 (the "op" header field).
enum class BagOp : std::uint8_t {
  message_data = 0x02,
  bag_header = 0x03,
  index_data = 0x04,
  chunk = 0x05,
  chunk_info = 0x06,
  connection = 0x07,
};

// A header field's value ("name=value" fields, each prefixed by its length).
inline std::optional<std::string_view> field(std::string_view header, std::string_view name) {
  ByteCursor fields(header);
  while (!fields.empty()) {
    const std::string_view f = fields.prefixed32("header field");
    const std::size_t equals = f.find('=');
    if (equals == std::string_view::npos) throw CutRecord("a header field without '='");
    if (f.substr(0, equals) == name) return f.substr(equals + 1);
  }
  return std::nullopt;
}

inline std::string_view required(std::string_view header, std::string_view name) {
  const auto value = field(header, name);
  if (!value) throw CutRecord("no \"" + std::string(name) + "\" field in the record's header");
  return *value;
}

/// A field's value as the little-endian number of its size. Throws CutRecord naming it.
template <typename T>
T number_value(std::string_view bytes, std::string_view name) {
  if (bytes.data() == nullptr) {  // a BagRecordKeys field the header does not have
    throw CutRecord("no \"" + std::string(name) + "\" field in the record's header");
  }
  if (bytes.size() != sizeof(T)) {
    throw CutRecord("field \"" + std::string(name) + "\" has " + std::to_string(bytes.size()) +
                    " bytes, expected " + std::to_string(sizeof(T)));
  }
  return ByteCursor(bytes).number<T>(name.data());
}

template <typename T>
T number_field(std::string_view header, std::string_view name) {
  return number_value<T>(required(header, name), name);
}

/// The fields the reader looks at in every record (op) and in every message (conn, time), taken
/// in one scan of the header, since it reads two records a sample; empty when absent.
struct BagRecordKeys {
  std::string_view op, conn, time;
};

inline BagRecordKeys record_keys(std::string_view header) {
  BagRecordKeys keys;
  ByteCursor fields(header);
  while (!fields.empty()) {
    const std::string_view f = fields.prefixed32("header field");
    if (f.starts_with("op=")) {
      keys.op = f.substr(3);
    } else if (f.starts_with("conn=")) {
      keys.conn = f.substr(5);
    } else if (f.starts_with("time=")) {
      keys.time = f.substr(5);
    } else if (f.find('=') == std::string_view::npos) {
      throw CutRecord("a header field without '='");
    }
  }
  return keys;
}

/// One record: its header's fields and its data.
struct BagRecord {
  std::string_view header, data;
};

/// The record at byte at of bytes; at moves past it. Throws CutRecord.
inline BagRecord bag_record_at(std::string_view bytes, std::uint64_t& at) {
  ByteCursor cursor(bytes.substr(at));
  BagRecord record;
  record.header = cursor.prefixed32("record header");
  record.data = cursor.prefixed32("record data");
  at += cursor.offset();
  return record;
}

/// The bag header's fields: where the index section starts (0: the recorder never closed the
/// bag) and how many connection and chunk info records it holds.
struct BagHeader {
  std::uint64_t index_pos = 0;
  std::uint32_t conn_count = 0, chunk_count = 0;
};

/// The bag header, the record at byte at (after the version line); nullopt when that record is
/// of another kind. Throws CutRecord.
inline std::optional<BagHeader> bag_header_at(std::string_view bytes, std::uint64_t at) {
  const BagRecord record = bag_record_at(bytes, at);
  if (number_field<std::uint8_t>(record.header, "op") !=
      static_cast<std::uint8_t>(BagOp::bag_header)) {
    return std::nullopt;
  }
  return BagHeader{number_field<std::uint64_t>(record.header, "index_pos"),
                   number_field<std::uint32_t>(record.header, "conn_count"),
                   number_field<std::uint32_t>(record.header, "chunk_count")};
}

}  // namespace imutrack::bags
