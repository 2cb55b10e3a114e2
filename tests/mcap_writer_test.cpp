// What McapWriter (through McapEstimateWriter) writes, read back by McapReader and checked
// record by record against the specification: the magic at both ends, the data section's and
// the summary's CRCs, every summary offset, chunk index and message index pointing at records
// of their kind, the statistics counting what is there, and the messages decoding to what was
// written, at the log's UTC start plus t.
#include <gtest/gtest.h>
#include <zlib.h>

#include <fstream>
#include <map>
#include <string>

#include "imutrack/bags/byte_cursor.hpp"
#include "imutrack/bags/imu_messages.hpp"
#include "imutrack/bags/mcap_estimate_writer.hpp"
#include "imutrack/bags/mcap_reader.hpp"
#include "imutrack/logs/output_file.hpp"
#include "support/temp_dir.hpp"

namespace imutrack::bags {
namespace {

constexpr std::int64_t kStartNs = 1'700'000'000'123'456'789;

std::string contents(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

std::uint32_t crc(std::string_view b) {
  return static_cast<std::uint32_t>(crc32_z(0, reinterpret_cast<const Bytef*>(b.data()), b.size()));
}

std::uint8_t opcode_at(const std::string& file, std::uint64_t offset) {
  return static_cast<std::uint8_t>(file.at(offset));
}

// n estimates and readings at 1 kHz: enough for several chunks of 64 KiB.
std::string write_file(testing::TempDir& dir, int n) {
  const std::string path = dir.file("estimates.mcap");
  McapEstimateWriter writer(OutputFile(path, OutputMode::replace), kStartNs,
                            McapEstimateWriter::Readings::written);
  for (int k = 0; k < n; ++k) {
    Estimate e;
    e.t_s = k * 1e-3;
    e.q = Eigen::Quaterniond(Eigen::AngleAxisd(0.001 * k, Eigen::Vector3d::UnitZ()));
    e.omega_rad_s = {0.01 * k, -0.5, 1.0};
    ImuSample s;
    s.t_s = e.t_s;
    s.gyro_rad_s = {0.1, 0.2, 0.001 * k};
    s.accel_m_s2 = Eigen::Vector3d(0, 0, 9.81);
    if (k % 2 == 0) s.mag_uT = Eigen::Vector3d(20, 0, -40);
    writer.write_reading(s);
    writer.write(e);
  }
  writer.close();
  return path;
}

TEST(McapWriter, EveryRecordIsWhereTheSummarySaysWithItsCrcs) {
  testing::TempDir dir;
  const int n = 3000;
  const std::string path = write_file(dir, n);
  const std::string file = contents(path);
  ASSERT_EQ(file.substr(0, 8), std::string(mcap::kMagic));
  ASSERT_EQ(file.substr(file.size() - 8), std::string(mcap::kMagic));

  McapReader reader(path);  // checks every CRC itself
  std::map<std::string, int> kinds;
  mcap::Footer footer;
  std::vector<mcap::SummaryOffset> groups;
  std::vector<mcap::ChunkIndex> chunks;
  mcap::Statistics statistics;
  std::uint64_t data_end_offset = 0;
  std::map<std::string, std::uint16_t> channel_of;
  std::map<std::uint16_t, std::uint64_t> messages_by_channel;
  std::int64_t last_stamp = 0;
  for (McapReader::Item item; reader.next(item);) {
    ++kinds[mcap::record_name(item.record)];
    if (auto* f = std::get_if<mcap::Footer>(&item.record)) footer = *f;
    if (auto* g = std::get_if<mcap::SummaryOffset>(&item.record)) groups.push_back(*g);
    if (auto* c = std::get_if<mcap::ChunkIndex>(&item.record)) chunks.push_back(*c);
    if (auto* s = std::get_if<mcap::Statistics>(&item.record)) statistics = *s;
    if (std::holds_alternative<mcap::DataEnd>(item.record)) data_end_offset = item.offset;
    if (auto* c = std::get_if<mcap::Channel>(&item.record))
      channel_of[std::string(c->topic)] = c->id;
    if (auto* m = std::get_if<mcap::Message>(&item.record)) {
      ++messages_by_channel[m->channel_id];
      ASSERT_TRUE(item.in_chunk);
      if (m->channel_id == channel_of.at("/imutrack/imu")) {
        ImuMessage imu;
        decode_imu(m->data, MessageEncoding::cdr, imu);
        EXPECT_EQ(static_cast<std::uint64_t>(imu.stamp.ns), m->log_time_ns);
        last_stamp = imu.stamp.ns;
      }
    }
  }
  // Magic, header, schemas and channels, chunks with their indexes, the data end, the summary.
  EXPECT_EQ(kinds["Header"], 1);
  EXPECT_EQ(kinds["Schema"], 2 * 4);  // in the data section, and again in the summary
  EXPECT_EQ(kinds["Channel"], 2 * 4);
  EXPECT_EQ(kinds["Message"], n * 2 + n * 2 - n / 2);  // orientation, imu, readings, mag
  EXPECT_GT(chunks.size(), 2u);
  EXPECT_EQ(kinds["ChunkIndex"], static_cast<int>(chunks.size()));
  EXPECT_EQ(last_stamp, kStartNs + std::int64_t{n - 1} * 1'000'000);

  // The data section's CRC, by its definition: every byte before the DataEnd.
  ByteCursor data_end(std::string_view(file).substr(data_end_offset + 9, 4));
  EXPECT_EQ(data_end.u32("crc"), crc(std::string_view(file).substr(0, data_end_offset)));
  // The summary starts right after the DataEnd; its CRC runs to the footer's second field.
  EXPECT_EQ(footer.summary_start, data_end_offset + 9 + 4);
  const std::uint64_t footer_offset = file.size() - 8 - (9 + 20);
  ASSERT_EQ(opcode_at(file, footer_offset), 0x02);
  EXPECT_EQ(footer.summary_crc,
            crc(std::string_view(file).substr(footer.summary_start,
                                              footer_offset + 9 + 16 - footer.summary_start)));
  // Each summary offset names a run of records of its opcode alone, and they tile the summary.
  ASSERT_EQ(groups.size(), 4u);
  std::uint64_t expected_start = footer.summary_start;
  for (const mcap::SummaryOffset& g : groups) {
    EXPECT_EQ(g.group_start, expected_start);
    ByteCursor run(std::string_view(file).substr(g.group_start, g.group_length));
    while (!run.empty()) {
      EXPECT_EQ(run.u8("opcode"), g.group_opcode);
      run.take(run.u64("length"), "record");
    }
    expected_start += g.group_length;
  }
  EXPECT_EQ(expected_start, footer.summary_offset_start);
  ASSERT_EQ(opcode_at(file, footer.summary_offset_start), 0x0E);
  // Each chunk index points at its chunk, and at its message indexes.
  for (const mcap::ChunkIndex& c : chunks) {
    EXPECT_EQ(opcode_at(file, c.chunk_start_offset), 0x06);
    EXPECT_EQ(opcode_at(file, c.chunk_start_offset + c.chunk_length), 0x07);
    EXPECT_EQ(c.message_index_offsets.size(), 4u);
    for (const auto& [channel, offset] : c.message_index_offsets) {
      EXPECT_EQ(opcode_at(file, offset), 0x07) << channel;
    }
    EXPECT_LE(c.compressed_size, c.uncompressed_size);
  }
  EXPECT_EQ(statistics.message_count, static_cast<std::uint64_t>(kinds["Message"]));
  EXPECT_EQ(statistics.channel_count, 4u);
  EXPECT_EQ(statistics.chunk_count, chunks.size());
  EXPECT_EQ(statistics.message_start_time_ns, static_cast<std::uint64_t>(kStartNs));
  EXPECT_EQ(statistics.channel_message_counts, messages_by_channel);
}

TEST(McapWriter, ItsMessagesDecodeToWhatWasWritten) {
  testing::TempDir dir;
  const std::string path = write_file(dir, 10);
  McapReader reader(path);
  std::map<std::uint16_t, std::string> topic_of;
  int readings = 0, estimates = 0;
  for (McapReader::Item item; reader.next(item);) {
    if (auto* c = std::get_if<mcap::Channel>(&item.record)) {
      topic_of[c->id] = std::string(c->topic);
      EXPECT_EQ(c->message_encoding, "cdr");
    }
    const auto* m = std::get_if<mcap::Message>(&item.record);
    if (!m) continue;
    const std::string& topic = topic_of.at(m->channel_id);
    const int k = static_cast<int>((m->log_time_ns - kStartNs) / 1'000'000);
    if (topic == "/imu/data") {
      ImuMessage imu;
      decode_imu(m->data, MessageEncoding::cdr, imu);
      EXPECT_EQ(imu.angular_velocity_rad_s, Eigen::Vector3d(0.1, 0.2, 0.001 * k));
      EXPECT_TRUE(imu.has_linear_acceleration);
      EXPECT_FALSE(imu.has_orientation);
      ++readings;
    } else if (topic == "/imutrack/imu") {
      ImuMessage imu;
      decode_imu(m->data, MessageEncoding::cdr, imu);
      EXPECT_TRUE(imu.has_orientation);
      EXPECT_FALSE(imu.has_linear_acceleration);
      EXPECT_NEAR(imu.orientation.angularDistance(
                      Eigen::Quaterniond(Eigen::AngleAxisd(0.001 * k, Eigen::Vector3d::UnitZ()))),
                  0.0, 1e-15);
      ++estimates;
    } else if (topic == "/imu/mag") {
      MagneticFieldMessage mag;
      decode_magnetic_field(m->data, MessageEncoding::cdr, mag);
      EXPECT_NEAR((mag.field_T - Eigen::Vector3d(20e-6, 0, -40e-6)).norm(), 0.0, 1e-18);
      EXPECT_EQ(k % 2, 0);
    }
  }
  EXPECT_EQ(readings, 10);
  EXPECT_EQ(estimates, 10);
}

}  // namespace
}  // namespace imutrack::bags
