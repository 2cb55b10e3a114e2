// McapReader over a file of many chunks: every message comes out once and in order; a chunk's
// error (here its records' CRC) is reported when the reader reaches that chunk, after every
// message of the chunks before it; and the file cut off anywhere before its footer, as a
// recorder killed leaves it, gives the messages of every whole chunk before the cut.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "imutrack/bags/mcap_reader.hpp"
#include "imutrack/bags/mcap_writer.hpp"
#include "imutrack/logs/io_error.hpp"
#include "imutrack/logs/output_file.hpp"
#include "support/temp_dir.hpp"

namespace imutrack::bags {
namespace {

constexpr int kMessages = 3000;

// kMessages messages of 100 bytes each, their number in the first four, in chunks of about 4 KB.
std::string write_file(const testing::TempDir& dir) {
  const std::string path = dir.file("chunks.mcap");
  McapWriter::Options options;
  options.chunk_bytes = 4096;
  McapWriter writer(OutputFile(path, OutputMode::replace), options);
  const auto channel =
      writer.add_channel(writer.add_schema("test/Counter", "ros2msg", "int32 n"), "/n", "cdr");
  for (int k = 0; k < kMessages; ++k) {
    std::string data(100, '\x5A');
    std::memcpy(data.data(), &k, sizeof k);
    writer.write(channel, 1000 + k, 1000 + k, data);
  }
  writer.close();
  return path;
}

struct Read {
  std::vector<int> numbers;                  // each message's
  std::vector<std::uint64_t> chunk_offsets;  // the chunks the messages came from, in order
  std::vector<std::size_t> messages_before;  // how many messages came before each of them
  std::string error;
  std::string cut_short;
};

Read read_all(const std::string& path) {
  Read read;
  try {
    McapReader reader(path);
    for (McapReader::Item item; reader.next(item);) {
      const auto* message = std::get_if<mcap::Message>(&item.record);
      if (message == nullptr) continue;
      if (read.chunk_offsets.empty() || read.chunk_offsets.back() != item.offset) {
        read.chunk_offsets.push_back(item.offset);
        read.messages_before.push_back(read.numbers.size());
      }
      int n;
      std::memcpy(&n, message->data.data(), sizeof n);
      read.numbers.push_back(n);
    }
    read.cut_short = reader.cut_short();
  } catch (const IoError& e) {
    read.error = e.what();
  }
  return read;
}

// A chunk record's uncompressed_crc: after its opcode, length, start and end times and size.
constexpr std::size_t kChunkCrcAt = 1 + 8 + 8 + 8 + 8;

// The DataEnd's CRC, the last 4 bytes before the summary, which the footer locates: its
// summary_start is the first field after its opcode and length, 20 + 8 bytes from the end.
std::size_t data_end_crc_at(const std::string& bytes) {
  std::uint64_t summary_start;
  std::memcpy(&summary_start, bytes.data() + bytes.size() - 8 - 20, sizeof summary_start);
  return summary_start - 4;
}

TEST(McapReaderChunks, EveryMessageComesOutOnceInOrder) {
  testing::TempDir dir;
  const Read read = read_all(write_file(dir));
  EXPECT_EQ(read.error, "");
  ASSERT_EQ(read.numbers.size(), std::size_t{kMessages});
  for (int k = 0; k < kMessages; ++k) ASSERT_EQ(read.numbers[k], k);
  EXPECT_GT(read.chunk_offsets.size(), 20u);
}

TEST(McapReaderChunks, AChunksErrorComesAfterEveryMessageBeforeIt) {
  testing::TempDir dir;
  const std::string path = write_file(dir);
  const Read intact = read_all(path);
  ASSERT_GT(intact.chunk_offsets.size(), 3u);
  std::string bytes = testing::read_file(path);
  // Without the data section's CRC, each chunk's own is checked, by the prefetching thread.
  const std::size_t data_crc = data_end_crc_at(bytes);
  ASSERT_EQ(bytes.at(data_crc - 9), 0x0F);  // the DataEnd's opcode
  bytes.replace(data_crc, 4, std::string(4, '\0'));
  for (const std::size_t bad : {std::size_t{0}, std::size_t{2}, intact.chunk_offsets.size() - 1}) {
    std::string broken = bytes;
    const std::uint64_t chunk = intact.chunk_offsets[bad];
    ++broken[chunk + kChunkCrcAt];
    const std::string broken_path = dir.write("broken.mcap", broken);
    const Read read = read_all(broken_path);
    EXPECT_EQ(read.error.find(broken_path + ": byte " + std::to_string(chunk) +
                              " (Chunk): its records' CRC is "),
              0u)
        << read.error;
    ASSERT_EQ(read.numbers.size(), intact.messages_before[bad]) << "chunk " << bad;
    for (std::size_t k = 0; k < read.numbers.size(); ++k) ASSERT_EQ(read.numbers[k], int(k));
  }
}

TEST(McapReaderChunks, AFileCutOffBeforeItsFooterGivesEveryWholeChunkBeforeTheCut) {
  testing::TempDir dir;
  const std::string path = write_file(dir);
  const Read whole = read_all(path);
  ASSERT_EQ(whole.cut_short, "");
  const std::string bytes = testing::read_file(path);
  const std::vector<std::uint64_t>& chunks = whole.chunk_offsets;
  for (std::size_t c = 1; c < chunks.size(); c += 7) {
    // At the chunk's first byte (after the message indexes of the one before), in its prefix,
    // and in its records.
    for (const std::uint64_t cut : {chunks[c], chunks[c] + 5, chunks[c] + 200}) {
      const std::string cut_path = dir.write("cut.mcap", bytes.substr(0, cut));
      const Read read = read_all(cut_path);
      EXPECT_EQ(read.error, "");
      ASSERT_EQ(read.numbers.size(), whole.messages_before[c]) << "cut at byte " << cut;
      for (std::size_t k = 0; k < read.numbers.size(); ++k) ASSERT_EQ(read.numbers[k], int(k));
      const std::string where = cut == chunks[c] ? ": the file ends here, before the footer"
                                : cut == chunks[c] + 5
                                    ? " (record): the file ends in this record, before the footer"
                                    : " (Chunk): the file ends in this record, before the footer";
      EXPECT_EQ(read.cut_short.find(cut_path + ": byte " + std::to_string(chunks[c]) + where), 0u)
          << read.cut_short;
    }
  }
  // In the summary, after the DataEnd: every message.
  const std::size_t summary = data_end_crc_at(bytes) + 4;
  const Read read = read_all(dir.write("cut.mcap", bytes.substr(0, summary + 3)));
  EXPECT_EQ(read.numbers.size(), std::size_t{kMessages});
  EXPECT_NE(read.cut_short.find(": byte " + std::to_string(summary) + " (record): the file ends"),
            std::string::npos)
      << read.cut_short;
}

}  // namespace
}  // namespace imutrack::bags
