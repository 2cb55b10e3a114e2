#include "imutrack/bags/mcap_reader.hpp"

#include <cstring>

#include "imutrack/bags/byte_cursor.hpp"
#include "imutrack/bags/chunk_decompression.hpp"
#include "imutrack/logs/io_error.hpp"
#include "mapped_file.hpp"
#include "mcap_crc.hpp"

namespace imutrack::bags {

McapReader::McapReader(const std::string& path, Crcs crcs)
    : path_(path),
      file_(std::make_unique<MappedFile>(path)),
      bytes_(file_->bytes()),
      check_crcs_(crcs == Crcs::checked) {
  if (!bytes_.starts_with(mcap::kMagic)) {
    throw IoError::in_file(path_, "not an MCAP file (it does not start with MCAP's magic bytes)");
  }
  at_ = mcap::kMagic.size();
  has_footer_ = mcap::footer_offset(bytes_).has_value();
  data_crc_at_end_ = check_crcs_ && has_data_section_crc();
}

// Whether the DataEnd before the summary (or the footer) carries a CRC: the footer and the
// DataEnd sit at offsets the footer gives, so this costs two reads of a few bytes. A file cut
// short has neither, and says no.
bool McapReader::has_data_section_crc() const {
  constexpr std::size_t kDataEndRecord = mcap::kRecordPrefixBytes + 4;
  const std::optional<std::uint64_t> footer_at = mcap::footer_offset(bytes_);
  if (!footer_at || *footer_at < mcap::kMagic.size() + kDataEndRecord) return false;
  const std::uint64_t footer = *footer_at;
  std::uint64_t summary_start;
  std::memcpy(&summary_start, bytes_.data() + footer + mcap::kRecordPrefixBytes,
              sizeof summary_start);
  const std::uint64_t data_end = (summary_start != 0 ? summary_start : footer) - kDataEndRecord;
  if (data_end >= footer || bytes_[data_end] != static_cast<char>(mcap::Opcode::data_end)) {
    return false;
  }
  std::uint32_t crc;
  std::memcpy(&crc, bytes_.data() + data_end + mcap::kRecordPrefixBytes, sizeof crc);
  return crc != 0;
}

McapReader::~McapReader() = default;

void McapReader::fail(std::uint64_t offset, const char* record, const std::string& what) const {
  throw IoError::in_file(path_, "byte " + std::to_string(offset) + " (" + record + "): " + what);
}

bool McapReader::end_cut_short(std::uint64_t offset, const char* record, const std::string& what) {
  if (has_footer_) fail(offset, record, what);
  done_ = true;
  const std::string at = path_ + ": byte " + std::to_string(offset);
  constexpr const char* kCutOff = ", as where the writer was cut off: ";
  if (std::strcmp(record, "closing magic") == 0) {
    cut_short_ = at + " (closing magic): the file ends in it" + kCutOff + "every record was read";
  } else if (offset == bytes_.size()) {
    cut_short_ = at + ": the file ends here, before the footer its writer writes last" + kCutOff +
                 "read up to there";
  } else {
    cut_short_ = at + " (" + record + "): the file ends in this record, before the footer its " +
                 "writer writes last" + kCutOff + "read up to it";
  }
  return false;
}

bool McapReader::next(Item& item) {
  if (in_chunk_ && next_in_chunk(item)) return true;
  if (done_) return false;
  const std::uint64_t offset = at_;
  const std::uint64_t left = bytes_.size() - offset;
  if (left < mcap::kRecordPrefixBytes) {
    return end_cut_short(offset, "record",
                         "the file is cut short: " + std::to_string(mcap::kRecordPrefixBytes) +
                             " bytes needed, " + std::to_string(left) + " left");
  }
  const auto opcode = static_cast<std::uint8_t>(bytes_[offset]);
  std::uint64_t length;
  std::memcpy(&length, bytes_.data() + offset + 1, sizeof length);
  if (length > left - mcap::kRecordPrefixBytes) {
    return end_cut_short(offset, mcap::opcode_name(opcode),
                         "the file is cut short: " + std::to_string(length) + " bytes needed, " +
                             std::to_string(left - mcap::kRecordPrefixBytes) + " left");
  }
  const std::string_view body = bytes_.substr(offset + mcap::kRecordPrefixBytes, length);
  extend_data_crc(offset);
  at_ = offset + mcap::kRecordPrefixBytes + length;
  try {
    item.record = mcap::parse_record(opcode, body);
  } catch (const CutRecord& e) {
    fail(offset, mcap::opcode_name(opcode), e.what());
  }
  item.offset = offset;
  item.in_chunk = false;
  item.offset_in_chunk = 0;
  if (const auto* chunk = std::get_if<mcap::Chunk>(&item.record)) {
    chunk_offset_ = offset;
    extend_data_crc(at_);  // while the chunk's bytes are in the cache for its messages
    open_chunk(*chunk);
    return next(item);
  }
  check_crcs(item);
  return true;
}

void McapReader::extend_data_crc(std::uint64_t to) {
  if (!data_crc_at_end_ || to <= data_crc_upto_) return;
  data_crc_ = crc32_of(bytes_.substr(data_crc_upto_, to - data_crc_upto_), data_crc_);
  data_crc_upto_ = to;
}

void McapReader::open_chunk(const mcap::Chunk& chunk) {
  try {
    chunk_records_ =
        decompress_chunk(chunk.compression, chunk.records, chunk.uncompressed_size, scratch_);
  } catch (const BadChunk& e) {
    fail(chunk_offset_, "Chunk", e.what());
  }
  // The data section's CRC, when the file has one, covers the chunk's bytes as stored; the
  // decompression of bytes that are intact is checked by its own size (and the codec's frame
  // checks). Each byte is checked once: by that CRC, else by the chunk's own.
  if (check_crcs_ && chunk.uncompressed_crc != 0 && !data_crc_at_end_) {
    const std::uint32_t crc = crc32_of(chunk_records_);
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
  ByteCursor cursor(chunk_records_.substr(offset));
  std::uint8_t opcode = 0;
  try {
    opcode = cursor.u8("record opcode");
    const std::uint64_t length = cursor.u64("record length");
    const std::string_view body = cursor.take(length, "record");
    chunk_at_ += cursor.offset();
    auto* message = std::get_if<mcap::Message>(&item.record);
    if (message && opcode == static_cast<std::uint8_t>(mcap::Opcode::message)) {
      *message = mcap::parse_message(body);  // most records: no change of the variant's type
    } else if (opcode == static_cast<std::uint8_t>(mcap::Opcode::message)) {
      item.record = mcap::parse_message(body);
    } else {
      item.record = mcap::parse_record(opcode, body);
    }
  } catch (const CutRecord& e) {
    fail(chunk_offset_, "Chunk",
         "byte " + std::to_string(offset) + " of its records (" + mcap::opcode_name(opcode) +
             "): " + e.what());
  }
  item.offset = chunk_offset_;
  item.in_chunk = true;
  item.offset_in_chunk = offset;
  return true;
}

void McapReader::check_crcs(const Item& item) {
  if (const auto* end = std::get_if<mcap::DataEnd>(&item.record)) {
    // The data section's CRC: every byte from the magic to the DataEnd record.
    std::uint32_t crc = end->data_section_crc;
    if (check_crcs_ && end->data_section_crc != 0) {
      // Computed up to this record as the records went by, when the footer said to expect it.
      crc = data_crc_at_end_ ? data_crc_ : crc32_of(bytes_.substr(0, item.offset));
    }
    data_crc_at_end_ = false;  // the summary is not in the data section
    if (crc != end->data_section_crc) {
      fail(item.offset, "DataEnd",
           "the data section's CRC is " + std::to_string(crc) + ", the file says " +
               std::to_string(end->data_section_crc));
    }
  }
  if (const auto* footer = std::get_if<mcap::Footer>(&item.record)) {
    done_ = true;
    const std::uint64_t from = footer->summary_start != 0 ? footer->summary_start : item.offset;
    if (check_crcs_ && footer->summary_crc != 0 && from <= item.offset) {
      const std::uint32_t crc = summary_crc_of(bytes_, from, item.offset);
      if (crc != footer->summary_crc) {
        fail(item.offset, "Footer",
             "the summary's CRC is " + std::to_string(crc) + ", the file says " +
                 std::to_string(footer->summary_crc));
      }
    }
    check_end();
  }
}

void McapReader::check_end() {
  const std::string_view rest = bytes_.substr(at_);
  if (!rest.starts_with(mcap::kMagic)) {
    if (rest.size() < mcap::kMagic.size() && mcap::kMagic.starts_with(rest)) {
      end_cut_short(at_, "closing magic", "the file is cut short");
      return;
    }
    fail(at_, "closing magic",
         rest.size() < mcap::kMagic.size() ? "the file is cut short" : "not MCAP's magic bytes");
  }
  if (rest.size() > mcap::kMagic.size()) {
    fail(at_ + mcap::kMagic.size(), "end", "bytes after the closing magic");
  }
}

}  // namespace imutrack::bags
