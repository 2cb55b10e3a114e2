#include "imutrack/bags/mcap_reader.hpp"

#include <zlib.h>

#include <cstring>

#include "imutrack/bags/byte_cursor.hpp"
#include "imutrack/bags/chunk_decompression.hpp"
#include "imutrack/logs/io_error.hpp"

namespace imutrack::bags {

namespace {

constexpr std::size_t kRecordPrefix = 9;  // opcode (1) and length (8)

unsigned long crc_of(unsigned long crc, const char* bytes, std::size_t n) {
  return crc32_z(crc, reinterpret_cast<const Bytef*>(bytes), n);
}

const char* name_of(std::uint8_t opcode) {
  static constexpr const char* kNames[] = {
      "record",   "Header",        "Footer",        "Schema",     "Channel",         "Message",
      "Chunk",    "MessageIndex",  "ChunkIndex",    "Attachment", "AttachmentIndex", "Statistics",
      "Metadata", "MetadataIndex", "SummaryOffset", "DataEnd"};
  return opcode < std::size(kNames) ? kNames[opcode] : "record";
}

}  // namespace

McapReader::McapReader(std::string path) : path_(std::move(path)), file_(nullptr, std::fclose) {
  refuse_impossible_path(path_);
  file_.reset(std::fopen(path_.c_str(), "rb"));
  if (!file_) throw IoError::in_file(path_, std::string("cannot open: ") + std::strerror(errno));
  char magic[mcap::kMagic.size()];
  if (std::fread(magic, 1, sizeof magic, file_.get()) != sizeof magic ||
      std::string_view(magic, sizeof magic) != mcap::kMagic) {
    throw IoError::in_file(path_, "not an MCAP file (it does not start with MCAP's magic bytes)");
  }
  data_crc_ = crc_of(crc32_z(0, nullptr, 0), magic, sizeof magic);
  at_ = sizeof magic;
}

void McapReader::fail(std::uint64_t offset, const char* record, const std::string& what) const {
  throw IoError::in_file(path_, "byte " + std::to_string(offset) + " (" + record + "): " + what);
}

void McapReader::read_exact(char* into, std::size_t n, const char* what,
                            std::uint64_t record_offset) {
  const std::size_t got = std::fread(into, 1, n, file_.get());
  if (got != n) {
    fail(record_offset, what,
         "the file is cut short: " + std::to_string(n) + " bytes needed, " + std::to_string(got) +
             " left");
  }
  if (!past_data_end_) data_crc_ = crc_of(data_crc_, into, n);
  if (past_data_end_) summary_crc_ = crc_of(summary_crc_, into, n);
  at_ += n;
}

bool McapReader::next(Item& item) {
  if (in_chunk_ && next_in_chunk(item)) return true;
  if (done_) return false;
  char prefix[kRecordPrefix];
  const std::uint64_t offset = at_;
  const unsigned long crc_before = data_crc_;
  read_exact(prefix, sizeof prefix, "record", offset);
  const auto opcode = static_cast<std::uint8_t>(prefix[0]);
  std::uint64_t length;
  std::memcpy(&length, prefix + 1, sizeof length);
  if (length > (std::uint64_t{1} << 32)) {
    fail(offset, name_of(opcode),
         "a length of " + std::to_string(length) + " bytes (at most 4 GiB)");
  }
  if (opcode == static_cast<std::uint8_t>(mcap::Opcode::data_end)) {
    data_crc_ = crc_before;  // the data section's CRC ends before the DataEnd record
    past_data_end_ = true;
    summary_start_ = at_ + length;
  }
  read_body(opcode, length, offset);
  if (opcode == static_cast<std::uint8_t>(mcap::Opcode::data_end)) {
    summary_crc_ = crc32_z(0, nullptr, 0);  // the summary starts after the DataEnd
  }
  try {
    item.record = mcap::parse_record(opcode, body_);
  } catch (const CutRecord& e) {
    fail(offset, name_of(opcode), e.what());
  }
  item.offset = offset;
  item.in_chunk = false;
  item.offset_in_chunk = 0;
  if (const auto* chunk = std::get_if<mcap::Chunk>(&item.record)) {
    chunk_offset_ = offset;
    open_chunk(*chunk);
    return next(item);
  }
  check_crcs(item);
  return true;
}

void McapReader::read_body(std::uint8_t opcode, std::uint64_t length, std::uint64_t offset) {
  body_.resize(length);
  // The summary's CRC ends with the footer's summary_offset_start field: its first 16 bytes.
  constexpr std::size_t kFooterCrcBytes = 16;
  if (opcode == static_cast<std::uint8_t>(mcap::Opcode::footer) && length >= kFooterCrcBytes) {
    read_exact(body_.data(), kFooterCrcBytes, "Footer", offset);
    summary_crc_at_footer_ = summary_crc_;
    read_exact(body_.data() + kFooterCrcBytes, length - kFooterCrcBytes, "Footer", offset);
  } else {
    read_exact(body_.data(), body_.size(), name_of(opcode), offset);
  }
}

void McapReader::check_crcs(const Item& item) {
  if (const auto* end = std::get_if<mcap::DataEnd>(&item.record)) {
    if (end->data_section_crc != 0 && end->data_section_crc != data_crc_) {
      fail(item.offset, "DataEnd",
           "the data section's CRC is " + std::to_string(data_crc_) + ", the file says " +
               std::to_string(end->data_section_crc));
    }
  }
  if (const auto* footer = std::get_if<mcap::Footer>(&item.record)) {
    done_ = true;
    // This reader's CRC began after the DataEnd: it is the summary's when the summary starts
    // there, or is empty.
    const bool summary_from_data_end =
        footer->summary_start == 0 || footer->summary_start == summary_start_;
    if (footer->summary_crc != 0 && past_data_end_ && summary_from_data_end &&
        footer->summary_crc != summary_crc_at_footer_) {
      fail(item.offset, "Footer",
           "the summary's CRC is " + std::to_string(summary_crc_at_footer_) + ", the file says " +
               std::to_string(footer->summary_crc));
    }
    check_end();
  }
}

void McapReader::open_chunk(const mcap::Chunk& chunk) {
  try {
    decompress_chunk(chunk.compression, chunk.records, chunk.uncompressed_size, chunk_records_);
  } catch (const BadChunk& e) {
    fail(chunk_offset_, "Chunk", e.what());
  }
  if (chunk.uncompressed_crc != 0) {
    const unsigned long crc =
        crc_of(crc32_z(0, nullptr, 0), chunk_records_.data(), chunk_records_.size());
    if (crc != chunk.uncompressed_crc) {
      fail(chunk_offset_, "Chunk",
           "its records' CRC is " + std::to_string(crc) + ", the chunk says " +
               std::to_string(chunk.uncompressed_crc));
    }
  }
  chunk_at_ = 0;
  in_chunk_ = true;
}

bool McapReader::next_in_chunk(Item& item) {
  if (chunk_at_ == chunk_records_.size()) {
    in_chunk_ = false;
    return false;
  }
  const std::uint64_t offset = chunk_at_;
  ByteCursor cursor(std::string_view(chunk_records_).substr(offset));
  std::uint8_t opcode = 0;
  try {
    opcode = cursor.u8("record opcode");
    const std::uint64_t length = cursor.u64("record length");
    const std::string_view body = cursor.take(length, "record");
    chunk_at_ += cursor.offset();
    item.record = opcode == static_cast<std::uint8_t>(mcap::Opcode::message)
                      ? mcap::Record(mcap::parse_message(body))
                      : mcap::parse_record(opcode, body);
  } catch (const CutRecord& e) {
    fail(chunk_offset_, "Chunk",
         "byte " + std::to_string(offset) + " of its records (" + name_of(opcode) +
             "): " + e.what());
  }
  item.offset = chunk_offset_;
  item.in_chunk = true;
  item.offset_in_chunk = offset;
  return true;
}

void McapReader::check_end() {
  char magic[mcap::kMagic.size()];
  read_exact(magic, sizeof magic, "closing magic", at_);
  if (std::string_view(magic, sizeof magic) != mcap::kMagic) {
    fail(at_ - sizeof magic, "closing magic", "not MCAP's magic bytes");
  }
  if (std::fgetc(file_.get()) != EOF) fail(at_, "end", "bytes after the closing magic");
}

}  // namespace imutrack::bags
