// Reads an MCAP file from its start to its end, as a stream: every record in file order, with
// each chunk's records in its place (the Chunk record itself is not handed out). It needs no
// summary or index, so a file whose writer never wrote them reads as well. Checks what the spec
// lets a reader check: the magic at both ends, the data section's CRC (computed as the records
// pass, checked at the DataEnd) or, in a file without one, each chunk's uncompressed CRC, and
// the summary's CRC, whenever the writer filled them in (a zero CRC is "not computed").
//
// A file that ends without its footer and closing magic was cut off while being written (a
// recorder killed, a power cut): it is read up to its last whole record, and cut_short() says
// where it ends. In a file that has them, a record cut short is an error.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "imutrack/bags/chunk_decompression.hpp"
#include "imutrack/bags/mcap_records.hpp"

namespace imutrack::bags {

class MappedFile;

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

  /// Whether to compute the CRCs: a second pass over a file already checked need not.
  enum class Crcs : bool { checked, trusted };

  /// Opens path and checks its leading magic. Throws IoError naming the file.
  explicit McapReader(const std::string& path, Crcs crcs = Crcs::checked);
  ~McapReader();

  /// The next record; false after the Footer and the closing magic, or after the last whole
  /// record of a file cut short. Views in item stay valid until the next call. Throws IoError
  /// "file: byte N (Record): what" on a bad CRC, a chunk that does not decompress, bytes after
  /// the end, or a record cut short in a file that has its footer.
  bool next(Item& item);

  /// After next() returned false: "file: byte N: ..." where a file without its footer ends, as
  /// a writer cut off leaves it; empty for a whole file.
  const std::string& cut_short() const { return cut_short_; }

  const std::string& path() const { return path_; }

 private:
  bool next_in_chunk(Item& item);
  void open_chunk(const mcap::Chunk& chunk);
  void check_crcs(const Item& item);
  /// The data section's CRC, continued up to byte to (when the file has one to check).
  void extend_data_crc(std::uint64_t to);
  void check_end();
  /// Where the file's bytes end before its footer: an error in a file that has one, else the
  /// end of the reading (cut_short_), false.
  bool end_cut_short(std::uint64_t offset, const char* record, const std::string& what);
  bool has_data_section_crc() const;
  [[noreturn]] void fail(std::uint64_t offset, const char* record, const std::string& what) const;

  std::string path_;
  std::unique_ptr<MappedFile> file_;
  std::string_view bytes_;  // the whole file
  bool check_crcs_ = true;
  bool has_footer_ = false;  // the file ends with a Footer record and the closing magic
  std::string cut_short_;
  bool data_crc_at_end_ = false;  // the DataEnd has a CRC, which the reader will check
  std::uint32_t data_crc_ = 0;    // of the bytes before data_crc_upto_
  std::uint64_t data_crc_upto_ = 0;
  std::uint64_t at_ = 0;  // the next record's offset in the file
  ChunkScratch scratch_;  // a compressed chunk's records
  std::string_view chunk_records_;
  std::uint64_t chunk_offset_ = 0, chunk_at_ = 0;
  bool in_chunk_ = false, done_ = false;
};

}  // namespace imutrack::bags
