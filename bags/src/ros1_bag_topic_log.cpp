#include "ros1_bag_topic_log.hpp"

#include "bag_record_fields.hpp"
#include "imutrack/bags/byte_cursor.hpp"
#include "imutrack/bags/chunk_decompression.hpp"
#include "imutrack/logs/io_error.hpp"
#include "mapped_file.hpp"

namespace imutrack::bags {

Ros1BagTopicLog::Ros1BagTopicLog(const std::string& path)
    : TopicLog(path), file_(std::make_unique<MappedFile>(path)), bytes_(file_->bytes()) {
  if (!bytes_.starts_with(kRos1BagVersionLine)) {
    throw IoError::in_file(path,
                           "not a ROS 1 bag of format 2.0 (it does not start with "
                           "\"#ROSBAG V2.0\")");
  }
  at_ = kRos1BagVersionLine.size();
  try {
    const std::optional<BagHeader> header = bag_header_at(bytes_, at_);
    closed_ = header && header->index_pos != 0;
  } catch (const CutRecord&) {  // next() reports it
  }
}

Ros1BagTopicLog::~Ros1BagTopicLog() = default;

void Ros1BagTopicLog::fail(std::uint64_t offset, const std::string& what) const {
  throw IoError::in_file(path(), "byte " + std::to_string(offset) + ": " + what);
}

bool Ros1BagTopicLog::next(TopicMessage& message) {
  for (;;) {
    BagRecord record;
    if (in_chunk_) {
      const std::uint64_t offset = chunk_at_;
      if (next_in_chunk(record)) {
        try {
          if (take(record, record_keys(record.header), chunk_offset_, message)) return true;
        } catch (const CutRecord& e) {
          fail(chunk_offset_, "byte " + std::to_string(offset) + " of its chunk: " + e.what());
        }
        continue;
      }
    }
    const std::uint64_t offset = at_;
    if (!next_top_level(record)) return false;
    try {
      const BagRecordKeys keys = record_keys(record.header);
      if (number_value<std::uint8_t>(keys.op, "op") == static_cast<std::uint8_t>(BagOp::chunk)) {
        open_chunk(record, offset);
      } else if (take(record, keys, offset, message)) {
        return true;
      }
    } catch (const CutRecord& e) {
      fail(offset, e.what());
    }
  }
}

bool Ros1BagTopicLog::next_top_level(BagRecord& record) {
  if (at_ == bytes_.size()) {
    if (!closed_) say_cut_short("the bag ends here");
    return false;
  }
  try {
    record = bag_record_at(bytes_, at_);
  } catch (const CutRecord&) {
    if (closed_) fail(at_, "the file is cut short in the middle of a record");
    say_cut_short("the bag ends in the middle of this record");
    return false;
  }
  return true;
}

void Ros1BagTopicLog::say_cut_short(const char* where) {
  set_cut_short(path() + ": byte " + std::to_string(at_) + ": " + where +
                ", and its recorder never closed it (no index), as where the recorder was cut "
                "off: read up to there");
  at_ = bytes_.size();
}

bool Ros1BagTopicLog::next_in_chunk(BagRecord& record) {
  if (chunk_at_ == chunk_.size()) {
    in_chunk_ = false;
    return false;
  }
  try {
    record = bag_record_at(chunk_, chunk_at_);
  } catch (const CutRecord& e) {
    fail(chunk_offset_, "byte " + std::to_string(chunk_at_) + " of its chunk: " + e.what());
  }
  return true;
}

void Ros1BagTopicLog::open_chunk(const BagRecord& record, std::uint64_t offset) {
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

bool Ros1BagTopicLog::take(const BagRecord& record, const BagRecordKeys& keys, std::uint64_t offset,
                           TopicMessage& message) {
  const auto op = number_value<std::uint8_t>(keys.op, "op");
  if (op == static_cast<std::uint8_t>(BagOp::connection)) {
    const auto connection = number_value<std::uint32_t>(keys.conn, "conn");
    // The topic and type are in the record's data, itself a header of name=value fields.
    topic_of_connection_[connection] =
        topic_index(required(record.header, "topic"), required(record.data, "type"), "ros1");
    return false;
  }
  if (op != static_cast<std::uint8_t>(BagOp::message_data)) return false;  // index, chunk info
  const auto connection = number_value<std::uint32_t>(keys.conn, "conn");
  const auto topic = topic_of_connection_.find(connection);
  if (topic == topic_of_connection_.end()) {
    throw CutRecord("a message of connection " + std::to_string(connection) +
                    ", which no connection record before it names");
  }
  const auto time = number_value<std::uint64_t>(keys.time, "time");  // sec, then nsec (u32 each)
  const std::uint64_t sec = time & 0xFFFFFFFFu, nsec = time >> 32;
  message.topic = topic->second;
  message.receive_time_ns = sec * 1'000'000'000u + nsec;
  message.data = record.data;
  message.offset = offset;
  return true;
}

}  // namespace imutrack::bags
