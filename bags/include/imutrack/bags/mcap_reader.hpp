// Reads an MCAP file from its start to its end, as a stream: every record in file order, with
// each chunk's records in its place (the Chunk record itself is not handed out). It needs no
// summary or index, so a file whose writer never wrote them reads as well. Checks what the spec
// lets a reader check: the magic at both ends, each chunk's uncompressed CRC, the data section's
// CRC and the summary's, whenever the writer filled them in (a zero CRC is "not computed").
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include "imutrack/bags/mcap_records.hpp"

namespace imutrack::bags {

class McapReader {
 public:
  /// A record and where it is: its byte in the file, and when it lies in a chunk, its byte among
  /// the chunk's (uncompressed) records.
  struct Item {
    mcap::Record record;
    std::uint64_t offset = 0;
    bool in_chunk = false;
    std::uint64_t offset_in_chunk = 0;
  };

  /// Opens path and checks its leading magic. Throws IoError naming the file.
  explicit McapReader(std::string path);

  /// The next record; false after the Footer and the closing magic. Views in item stay valid
  /// until the next call. Throws IoError "file: byte N (Record): what" on a cut record, a bad
  /// CRC, a chunk that does not decompress or bytes after the end.
  bool next(Item& item);

  const std::string& path() const { return path_; }

 private:
  bool next_in_chunk(Item& item);
  void read_exact(char* into, std::size_t n, const char* what, std::uint64_t record_offset);
  void open_chunk(const mcap::Chunk& chunk);
  void read_body(std::uint8_t opcode, std::uint64_t length, std::uint64_t offset);
  void check_crcs(const Item& item);
  void check_end();
  [[noreturn]] void fail(std::uint64_t offset, const char* record, const std::string& what) const;

  std::string path_;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file_;
  std::uint64_t at_ = 0;  // the next byte's offset in the file
  std::string body_;      // the last top-level record's body
  std::string chunk_records_;
  std::uint64_t chunk_offset_ = 0, chunk_at_ = 0;
  bool in_chunk_ = false, done_ = false;
  // CRC-32 of every byte so far (the data section's, until the DataEnd) and of the summary.
  unsigned long data_crc_ = 0, summary_crc_ = 0, summary_crc_at_footer_ = 0;
  bool past_data_end_ = false;
  std::uint64_t summary_start_ = 0;
};

}  // namespace imutrack::bags
