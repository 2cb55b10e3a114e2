#include "ros1_bag_topic_log.hpp"

#include <optional>

#include "imutrack/bags/byte_cursor.hpp"
#include "imutrack/bags/chunk_decompression.hpp"
#include "imutrack/logs/io_error.hpp"
#include "mapped_file.hpp"

namespace imutrack::bags {

namespace {

// The record kinds of bag format 2.0 (the "op" header field).
enum class Op : std::uint8_t {
  message_data = 0x02,
  bag_header = 0x03,
  index_data = 0x04,
  chunk = 0x05,
  chunk_info = 0x06,
  connection = 0x07,
};

// A header field's value ("name=value" fields, each prefixed by its length).
std::optional<std::string_view> field(std::string_view header, std::string_view name) {
  ByteCursor fields(header);
  while (!fields.empty()) {
    const std::string_view f = fields.prefixed32("header field");
    const std::size_t equals = f.find('=');
    if (equals == std::string_view::npos) throw CutRecord("a header field without '='");
    if (f.substr(0, equals) == name) return f.substr(equals + 1);
  }
  return std::nullopt;
}

std::string_view required(std::string_view header, std::string_view name) {
  const auto value = field(header, name);
  if (!value) throw CutRecord("no \"" + std::string(name) + "\" field in the record's header");
  return *value;
}

template <typename T>
T number_field(std::string_view header, std::string_view name) {
  const std::string_view bytes = required(header, name);
  if (bytes.size() != sizeof(T)) {
    throw CutRecord("field \"" + std::string(name) + "\" has " + std::to_string(bytes.size()) +
                    " bytes, expected " + std::to_string(sizeof(T)));
  }
  return ByteCursor(bytes).number<T>(name.data());
}

}  // namespace

Ros1BagTopicLog::Ros1BagTopicLog(const std::string& path)
    : TopicLog(path), file_(std::make_unique<MappedFile>(path)), bytes_(file_->bytes()) {
  if (!bytes_.starts_with(kRos1BagVersionLine)) {
    throw IoError::in_file(path,
                           "not a ROS 1 bag of format 2.0 (it does not start with "
                           "\"#ROSBAG V2.0\")");
  }
  at_ = kRos1BagVersionLine.size();
}

Ros1BagTopicLog::~Ros1BagTopicLog() = default;

void Ros1BagTopicLog::fail(std::uint64_t offset, const std::string& what) const {
  throw IoError::in_file(path(), "byte " + std::to_string(offset) + ": " + what);
}

bool Ros1BagTopicLog::next(TopicMessage& message) {
  for (;;) {
    Record record;
    if (in_chunk_) {
      const std::uint64_t offset = chunk_at_;
      if (next_in_chunk(record)) {
        try {
          if (take(record, chunk_offset_, message)) return true;
        } catch (const CutRecord& e) {
          fail(chunk_offset_, "byte " + std::to_string(offset) + " of its chunk: " + e.what());
        }
        continue;
      }
    }
    const std::uint64_t offset = at_;
    if (!next_top_level(record)) return false;
    try {
      if (number_field<std::uint8_t>(record.header, "op") == static_cast<std::uint8_t>(Op::chunk)) {
        open_chunk(record, offset);
      } else if (take(record, offset, message)) {
        return true;
      }
    } catch (const CutRecord& e) {
      fail(offset, e.what());
    }
  }
}

Ros1BagTopicLog::Record Ros1BagTopicLog::record_at(std::string_view bytes, std::uint64_t& at) {
  ByteCursor cursor(bytes.substr(at));
  Record record;
  record.header = cursor.prefixed32("record header");
  record.data = cursor.prefixed32("record data");
  at += cursor.offset();
  return record;
}

bool Ros1BagTopicLog::next_top_level(Record& record) {
  if (at_ == bytes_.size()) return false;
  try {
    record = record_at(bytes_, at_);
  } catch (const CutRecord&) {
    fail(at_, "the file is cut short in the middle of a record");
  }
  return true;
}

bool Ros1BagTopicLog::next_in_chunk(Record& record) {
  if (chunk_at_ == chunk_.size()) {
    in_chunk_ = false;
    return false;
  }
  try {
    record = record_at(chunk_, chunk_at_);
  } catch (const CutRecord& e) {
    fail(chunk_offset_, "byte " + std::to_string(chunk_at_) + " of its chunk: " + e.what());
  }
  return true;
}

void Ros1BagTopicLog::open_chunk(const Record& record, std::uint64_t offset) {
  const std::string_view compression = required(record.header, "compression");
  const auto size = number_field<std::uint32_t>(record.header, "size");
  try {
    chunk_ = decompress_chunk(compression, record.data, size, scratch_);
  } catch (const BadChunk& e) {
    fail(offset, std::string("chunk: ") + e.what());
  }
  chunk_at_ = 0;
  chunk_offset_ = offset;
  in_chunk_ = true;
}

bool Ros1BagTopicLog::take(const Record& record, std::uint64_t offset, TopicMessage& message) {
  const auto op = number_field<std::uint8_t>(record.header, "op");
  if (op == static_cast<std::uint8_t>(Op::connection)) {
    const auto connection = number_field<std::uint32_t>(record.header, "conn");
    // The topic and type are in the record's data, itself a header of name=value fields.
    topic_of_connection_[connection] =
        topic_index(required(record.header, "topic"), required(record.data, "type"), "ros1");
    return false;
  }
  if (op != static_cast<std::uint8_t>(Op::message_data)) return false;  // index, chunk info
  const auto connection = number_field<std::uint32_t>(record.header, "conn");
  const auto topic = topic_of_connection_.find(connection);
  if (topic == topic_of_connection_.end()) {
    throw CutRecord("a message of connection " + std::to_string(connection) +
                    ", which no connection record before it names");
  }
  ByteCursor time(required(record.header, "time"));
  const std::uint64_t sec = time.u32("time"), nsec = time.u32("time");
  message.topic = topic->second;
  message.receive_time_ns = sec * 1'000'000'000u + nsec;
  message.data = record.data;
  message.offset = offset;
  return true;
}

}  // namespace imutrack::bags
