// An MCAP file's messages as a TopicLog: each channel's topic, typed by its schema's name.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "imutrack/bags/mcap_reader.hpp"
#include "imutrack/bags/topic_log.hpp"

namespace imutrack::bags {

class McapTopicLog final : public TopicLog {
 public:
  McapTopicLog(const std::string& path, McapReader::Crcs crcs)
      : TopicLog(path), reader_(path, crcs) {}
  bool next(TopicMessage& message) override;

 private:
  McapReader reader_;
  McapReader::Item item_;
  std::unordered_map<std::uint16_t, std::string> schema_names_;
  /// By channel id (at most 65,535 of them): a lookup per message, no hashing.
  static constexpr std::uint32_t kNoTopic = UINT32_MAX;
  std::vector<std::uint32_t> topic_of_channel_;
};

}  // namespace imutrack::bags
