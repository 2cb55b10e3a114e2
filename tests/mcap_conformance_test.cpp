// The MCAP format's own conformance files (recordings/mcap-conformance, from foxglove/mcap):
// each read by McapReader as a stream must give the records its .json lists, field by field, in
// order (chunks opened in place, MessageIndex records left out, as the format's streamed-reader
// runners do). Then the same files, broken on purpose, must fail with the file and the offset.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "imutrack/bags/mcap_reader.hpp"
#include "imutrack/logs/io_error.hpp"
#include "support/temp_dir.hpp"

namespace imutrack::bags {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kConformance = fs::path(IMUTRACK_SOURCE_DIR) / "recordings/mcap-conformance";

// The conformance runners' form of a record: numbers as decimal strings, bytes as arrays of
// them, maps as objects, fields sorted by name.
json n(std::uint64_t v) {
  return std::to_string(v);
}
json bytes(std::string_view b) {
  json a = json::array();
  for (const char c : b) a.push_back(std::to_string(static_cast<unsigned char>(c)));
  return a;
}
json string_map(const mcap::StringMap& m) {
  json o = json::object();
  for (const auto& [k, v] : m) o[k] = v;
  return o;
}
json count_map(const std::map<std::uint16_t, std::uint64_t>& m) {
  json o = json::object();
  for (const auto& [k, v] : m) o[std::to_string(k)] = n(v);
  return o;
}

struct Fields {
  json pairs = json::array();
  Fields& operator()(const char* name, json value) {
    pairs.push_back(json::array({name, std::move(value)}));
    return *this;
  }
};

json fields_of(const mcap::Header& r) {
  return Fields()("library", r.library)("profile", r.profile).pairs;
}
json fields_of(const mcap::Footer& r) {
  return Fields()("summary_crc", n(r.summary_crc))(
             "summary_offset_start", n(r.summary_offset_start))("summary_start", n(r.summary_start))
      .pairs;
}
json fields_of(const mcap::Schema& r) {
  return Fields()("data", bytes(r.data))("encoding", r.encoding)("id", n(r.id))("name", r.name)
      .pairs;
}
json fields_of(const mcap::Channel& r) {
  return Fields()("id", n(r.id))("message_encoding", r.message_encoding)(
             "metadata", string_map(r.metadata))("schema_id", n(r.schema_id))("topic", r.topic)
      .pairs;
}
json fields_of(const mcap::Message& r) {
  return Fields()("channel_id", n(r.channel_id))("data", bytes(r.data))(
             "log_time", n(r.log_time_ns))("publish_time", n(r.publish_time_ns))("sequence",
                                                                                 n(r.sequence))
      .pairs;
}
json fields_of(const mcap::ChunkIndex& r) {
  return Fields()("chunk_length", n(r.chunk_length))("chunk_start_offset", n(r.chunk_start_offset))(
             "compressed_size", n(r.compressed_size))("compression", r.compression)(
             "message_end_time", n(r.message_end_time_ns))(
             "message_index_length", n(r.message_index_length))("message_index_offsets",
                                                                count_map(r.message_index_offsets))(
             "message_start_time", n(r.message_start_time_ns))("uncompressed_size",
                                                               n(r.uncompressed_size))
      .pairs;
}
json fields_of(const mcap::Attachment& r) {
  // (The runners leave out the attachment's CRC.)
  return Fields()("create_time", n(r.create_time_ns))("data", bytes(r.data))(
             "log_time", n(r.log_time_ns))("media_type", r.media_type)("name", r.name)
      .pairs;
}
json fields_of(const mcap::AttachmentIndex& r) {
  return Fields()("create_time", n(r.create_time_ns))("data_size", n(r.data_size))(
             "length", n(r.length))("log_time", n(r.log_time_ns))("media_type", r.media_type)(
             "name", r.name)("offset", n(r.offset))
      .pairs;
}
json fields_of(const mcap::Statistics& r) {
  return Fields()("attachment_count", n(r.attachment_count))("channel_count", n(r.channel_count))(
             "channel_message_counts", count_map(r.channel_message_counts))(
             "chunk_count", n(r.chunk_count))("message_count", n(r.message_count))(
             "message_end_time", n(r.message_end_time_ns))("message_start_time",
                                                           n(r.message_start_time_ns))(
             "metadata_count", n(r.metadata_count))("schema_count", n(r.schema_count))
      .pairs;
}
json fields_of(const mcap::Metadata& r) {
  return Fields()("metadata", string_map(r.metadata))("name", r.name).pairs;
}
json fields_of(const mcap::MetadataIndex& r) {
  return Fields()("length", n(r.length))("name", r.name)("offset", n(r.offset)).pairs;
}
json fields_of(const mcap::SummaryOffset& r) {
  return Fields()("group_length", n(r.group_length))("group_opcode", n(r.group_opcode))(
             "group_start", n(r.group_start))
      .pairs;
}
json fields_of(const mcap::DataEnd& r) {
  return Fields()("data_section_crc", n(r.data_section_crc)).pairs;
}
template <typename Other>
json fields_of(const Other&) {
  return "not expected in a streamed read";
}

json records_read(const fs::path& file) {
  McapReader reader(file.string());
  json records = json::array();
  for (McapReader::Item item; reader.next(item);) {
    if (std::holds_alternative<mcap::MessageIndex>(item.record)) continue;
    const json fields = std::visit([](const auto& r) { return fields_of(r); }, item.record);
    records.push_back({{"type", mcap::record_name(item.record)}, {"fields", fields}});
  }
  return records;
}

std::vector<fs::path> conformance_files() {
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(kConformance)) {
    if (e.path().extension() == ".mcap") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST(McapConformance, EveryFileReadsAsItsExpectedRecords) {
  const auto files = conformance_files();
  ASSERT_EQ(files.size(), 416u) << "the files of recordings/mcap-conformance";
  std::size_t messages = 0;
  for (const fs::path& file : files) {
    std::ifstream expected_file(fs::path(file).replace_extension(".json"));
    const json expected = json::parse(expected_file).at("records");
    const json got = records_read(file);
    ASSERT_EQ(got, expected) << file.filename();
    for (const auto& r : got) messages += r.at("type") == "Message";
  }
  EXPECT_GT(messages, 1000u);  // OneMessage, TenMessages and OneSchemalessMessage's variants
}

// A copy of a conformance file with one byte changed or the end cut off.
std::string broken_copy(testing::TempDir& dir, const std::string& name, std::size_t offset,
                        int change, std::size_t keep = std::string::npos) {
  std::ifstream in(kConformance / name, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  if (change) bytes[offset] = static_cast<char>(bytes[offset] + change);
  return dir.write("broken.mcap", bytes.substr(0, keep));
}

// The error reading the file, or what cut_short() says of it, or "no error".
std::string error_reading(const std::string& path) {
  try {
    McapReader reader(path);
    for (McapReader::Item item; reader.next(item);) {
    }
    if (!reader.cut_short().empty()) return "cut short: " + reader.cut_short();
  } catch (const IoError& e) {
    return e.what();
  }
  return "no error";
}

TEST(McapConformance, ABadCrcACutFileAndAWrongMagicNameTheFileAndTheOffset) {
  testing::TempDir dir;
  const std::string chunked = "OneMessage/OneMessage-ch-chx-mx-pad-rch-rsh-st-sum.mcap";
  // A byte of the chunk's records (its message's data, 1, 2, 3) changed: the data section's CRC
  // fails; with that CRC zeroed ("not computed"), the chunk's own.
  {
    std::ifstream in(kConformance / chunked, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    const std::size_t data = bytes.find(std::string("\x01\x02\x03", 3), 28);
    ASSERT_NE(data, std::string::npos);
    ++bytes[data];
    const std::string path = dir.write("broken.mcap", bytes);
    EXPECT_EQ(error_reading(path), path +
                                       ": byte 226 (DataEnd): the data section's CRC is "
                                       "2106521540, the file says 670025892");
    ASSERT_EQ(bytes[226], 0x0F);
    bytes.replace(226 + 9, 4, std::string(4, '\0'));
    const std::string without = dir.write("without.mcap", bytes);
    EXPECT_EQ(error_reading(without), without +
                                          ": byte 28 (Chunk): its records' CRC is 3660125308, "
                                          "the chunk says 3631196709");
  }
  // Cut in the middle of the summary, as a writer cut off leaves it: read up to there. A file
  // with its footer whose record runs past the end is cut, not cut off: an error.
  {
    const std::string path = broken_copy(dir, chunked, 0, 0, 300);
    EXPECT_EQ(error_reading(path), "cut short: " + path +
                                       ": byte 276 (Channel): the file ends in this record, "
                                       "before the footer its writer writes last, as where the "
                                       "writer was cut off: read up to it");
    const std::string at_a_record = broken_copy(dir, chunked, 0, 0, 276);
    EXPECT_EQ(error_reading(at_a_record),
              "cut short: " + at_a_record +
                  ": byte 276: the file ends here, before the footer its writer writes last, as "
                  "where the writer was cut off: read up to there");
    const std::string overrun = broken_copy(dir, chunked, 28 + 6, 1);  // the Chunk's length
    EXPECT_NE(error_reading(overrun).find(overrun + ": byte 28 (Chunk): the file is cut short: "),
              std::string::npos)
        << error_reading(overrun);
  }
  // The data section's CRC of an unchunked file.
  {
    const std::string plain = "OneMessage/OneMessage.mcap";
    std::ifstream in(kConformance / plain, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), {});
    const std::size_t data = bytes.find(std::string("\x01\x02\x03", 3));  // the message's data
    const std::string path = broken_copy(dir, plain, data, 1);
    EXPECT_NE(error_reading(path).find("(DataEnd): the data section's CRC is"), std::string::npos)
        << error_reading(path);
  }
  {
    const std::string path = broken_copy(dir, "OneMessage/OneMessage.mcap", 1, 1);
    EXPECT_EQ(error_reading(path),
              path + ": not an MCAP file (it does not start with MCAP's magic bytes)");
  }
}

}  // namespace
}  // namespace imutrack::bags
