// A ROS 1 bag (format 2.0, http://wiki.ros.org/Bags/Format/2.0) read front to back as a
// TopicLog: its chunks opened in turn (none, bz2 or lz4), each connection's topic and type taken
// from its connection record, the index records after the chunks passed over. A bag its
// recorder never closed (index_pos 0 in its header) is read up to its last whole record.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>

#include "bag_record_fields.hpp"
#include "imutrack/bags/chunk_decompression.hpp"
#include "imutrack/bags/topic_log.hpp"

namespace imutrack::bags {

class MappedFile;

inline constexpr std::string_view kRos1BagVersionLine = "#ROSBAG V2.0\n";

class Ros1BagTopicLog final : public TopicLog {
 public:
  explicit Ros1BagTopicLog(const std::string& path);
  ~Ros1BagTopicLog() override;
  bool next(TopicMessage& message) override;

 private:
  /// The next record outside a chunk; false at the end (cut short: cut_short() says where).
  bool next_top_level(BagRecord& record);
  void say_cut_short(const char* where);
  bool next_in_chunk(BagRecord& record);
  /// Handles a record; true when it is a message (then in message).
  bool take(const BagRecord& record, const BagRecordKeys& keys, std::uint64_t offset,
            TopicMessage& message);
  void open_chunk(const BagRecord& record, std::uint64_t offset);
  [[noreturn]] void fail(std::uint64_t offset, const std::string& what) const;

  std::unique_ptr<MappedFile> file_;
  std::string_view bytes_;  // the whole file
  bool closed_ = false;     // its header points at its index: it must be whole
  std::uint64_t at_ = 0;
  ChunkScratch scratch_;  // a compressed chunk's records
  std::string_view chunk_;
  std::uint64_t chunk_at_ = 0;
  std::uint64_t chunk_offset_ = 0;
  bool in_chunk_ = false;
  std::unordered_map<std::uint32_t, std::uint32_t> topic_of_connection_;
};

}  // namespace imutrack::bags
