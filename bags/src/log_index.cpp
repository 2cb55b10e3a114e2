#include "imutrack/bags/log_index.hpp"

#include <map>

#include "bag_record_fields.hpp"
#include "imutrack/bags/mcap_records.hpp"
#include "mapped_file.hpp"
#include "mcap_crc.hpp"
#include "ros1_bag_topic_log.hpp"

namespace imutrack::bags {

namespace {

// The topics as the index names them, one per name and type (as TopicLog::topic_index merges
// them), with their counts.
class IndexedTopics {
 public:
  explicit IndexedTopics(LogContents& contents) : contents_(contents) {}
  std::size_t add(std::string_view name, std::string_view type, std::string_view encoding) {
    for (std::size_t i = 0; i < contents_.topics.size(); ++i) {
      const TopicInfo& info = contents_.topics[i].info;
      if (info.name == name && info.type == type) return i;
    }
    contents_.topics.push_back(uncounted_topic(topic_info(name, type, encoding)));
    return contents_.topics.size() - 1;
  }
  void count(std::size_t topic, std::uint64_t messages) {
    contents_.topics[topic].count += messages;
  }

 private:
  LogContents& contents_;
};

// The summary section's records, from its start to its offsets (or the footer).
std::optional<LogContents> mcap_summary(const std::string& path, std::string_view bytes) {
  const std::optional<std::uint64_t> footer_offset = mcap::footer_offset(bytes);
  if (!footer_offset) return std::nullopt;
  const std::uint64_t footer_at = *footer_offset;
  const std::size_t magic = mcap::kMagic.size();
  const auto footer = std::get<mcap::Footer>(
      mcap::parse_record(static_cast<std::uint8_t>(mcap::Opcode::footer),
                         bytes.substr(footer_at + mcap::kRecordPrefixBytes,
                                      mcap::kFooterRecordBytes - mcap::kRecordPrefixBytes)));
  const std::uint64_t from = footer.summary_start, to = footer.summary_offset_start != 0
                                                            ? footer.summary_offset_start
                                                            : footer_at;
  if (from < magic || from > to || to > footer_at) return std::nullopt;
  // A summary that is not what its writer wrote is not trusted; the streamed pass says why.
  if (footer.summary_crc != 0 && summary_crc_of(bytes, from, footer_at) != footer.summary_crc) {
    return std::nullopt;
  }
  std::map<std::uint16_t, std::string_view> schema_names;
  std::vector<mcap::Channel> channels;
  std::optional<mcap::Statistics> statistics;
  for (std::uint64_t at = from; at < to;) {
    ByteCursor cursor(bytes.substr(at, to - at));
    const std::uint8_t opcode = cursor.u8("record opcode");
    const std::string_view body = cursor.prefixed64("record");
    at += cursor.offset();
    const mcap::Record record = mcap::parse_record(opcode, body);
    if (const auto* s = std::get_if<mcap::Schema>(&record)) schema_names[s->id] = s->name;
    if (const auto* c = std::get_if<mcap::Channel>(&record)) channels.push_back(*c);
    if (const auto* s = std::get_if<mcap::Statistics>(&record)) statistics = *s;
  }
  if (channels.empty()) return std::nullopt;  // a summary of chunk indexes alone
  LogContents contents;
  contents.path = path;
  contents.format = LogFormat::mcap;
  // An empty map of channel counts is "not available" (the spec), unless there is no message.
  contents.counted =
      statistics && (!statistics->channel_message_counts.empty() || statistics->message_count == 0);
  IndexedTopics topics(contents);
  for (const mcap::Channel& c : channels) {
    const auto schema = schema_names.find(c.schema_id);
    const std::size_t topic =
        topics.add(c.topic, schema == schema_names.end() ? "" : schema->second, c.message_encoding);
    if (!contents.counted) continue;
    const auto count = statistics->channel_message_counts.find(c.id);
    if (count != statistics->channel_message_counts.end()) topics.count(topic, count->second);
  }
  return contents;
}

// The index section at the bag header's index_pos: its connection records, then its chunk
// info records.
std::optional<LogContents> bag_index(const std::string& path, std::string_view bytes) {
  const std::optional<BagHeader> header = bag_header_at(bytes, kRos1BagVersionLine.size());
  if (!header) return std::nullopt;
  std::uint64_t at = header->index_pos;
  if (at == 0 || at >= bytes.size()) return std::nullopt;  // a bag never closed, or cut short
  LogContents contents;
  contents.path = path;
  contents.format = LogFormat::ros1_bag;
  IndexedTopics topics(contents);
  std::map<std::uint32_t, std::size_t> topic_of_connection;
  for (std::uint32_t i = 0; i < header->conn_count; ++i) {
    const BagRecord r = bag_record_at(bytes, at);
    if (number_field<std::uint8_t>(r.header, "op") != static_cast<std::uint8_t>(BagOp::connection))
      return std::nullopt;
    topic_of_connection[number_field<std::uint32_t>(r.header, "conn")] =
        topics.add(required(r.header, "topic"), required(r.data, "type"), "ros1");
  }
  for (std::uint32_t i = 0; i < header->chunk_count; ++i) {
    const BagRecord r = bag_record_at(bytes, at);
    if (number_field<std::uint8_t>(r.header, "op") != static_cast<std::uint8_t>(BagOp::chunk_info))
      return std::nullopt;
    ByteCursor counts(r.data);
    while (!counts.empty()) {
      const auto topic = topic_of_connection.find(counts.u32("chunk info connection"));
      if (topic == topic_of_connection.end()) return std::nullopt;
      topics.count(topic->second, counts.u32("chunk info count"));
    }
  }
  return contents;
}

}  // namespace

std::optional<LogContents> read_log_index(const std::string& path) {
  const LogFormat format = sniff_log_format(path);
  if (format == LogFormat::csv) return std::nullopt;
  const MappedFile file(path);
  try {
    return format == LogFormat::mcap ? mcap_summary(path, file.bytes())
                                     : bag_index(path, file.bytes());
  } catch (const CutRecord&) {
    return std::nullopt;  // an index cut short or malformed: not one to go by
  }
}

}  // namespace imutrack::bags
