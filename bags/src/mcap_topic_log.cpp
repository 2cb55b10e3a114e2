#include "mcap_topic_log.hpp"

#include "imutrack/logs/io_error.hpp"

namespace imutrack::bags {

bool McapTopicLog::next(TopicMessage& message) {
  while (reader_.next(item_)) {
    if (const auto* m = std::get_if<mcap::Message>(&item_.record)) {
      if (m->channel_id >= topic_of_channel_.size() ||
          topic_of_channel_[m->channel_id] == kNoTopic) {
        throw IoError::in_file(path(), "byte " + std::to_string(item_.offset) +
                                           " (Message): channel " + std::to_string(m->channel_id) +
                                           " has no Channel record before it");
      }
      message.topic = topic_of_channel_[m->channel_id];
      message.receive_time_ns = m->log_time_ns;
      message.data = m->data;
      message.offset = item_.offset;
      return true;
    }
    if (const auto* s = std::get_if<mcap::Schema>(&item_.record)) {
      schema_names_[s->id] = std::string(s->name);
    } else if (const auto* c = std::get_if<mcap::Channel>(&item_.record)) {
      const auto schema = schema_names_.find(c->schema_id);
      const std::string type = schema == schema_names_.end() ? "" : schema->second;
      if (c->id >= topic_of_channel_.size()) topic_of_channel_.resize(c->id + 1u, kNoTopic);
      topic_of_channel_[c->id] = topic_index(c->topic, type, c->message_encoding);
    }
  }
  set_cut_short(reader_.cut_short());
  return false;
}

}  // namespace imutrack::bags
