// Buffered output of whole lines to a file or standard output ("-"). Bytes reach the file only at
// line boundaries, so whatever happens to the writer -- an error later in the input, an exception,
// a kill -- every line already in the file is complete.
#pragma once

#include <cstddef>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

namespace imutrack {

class CsvFileWriter {
 public:
  /// Opens (truncates) path, or standard output for "-". Throws IoError if it cannot.
  explicit CsvFileWriter(std::string path);
  /// Flushes what is buffered; errors here are lost, so call close() to see them.
  ~CsvFileWriter();
  CsvFileWriter(const CsvFileWriter&) = delete;
  CsvFileWriter& operator=(const CsvFileWriter&) = delete;

  /// Space for one line of at most max_bytes; write it, then commit_line(end).
  char* begin_line(std::size_t max_bytes);
  /// Ends the line begun with begin_line at `end` (one past its last character, newline excluded).
  void commit_line(char* end);
  void write_line(std::string_view line);

  /// Writes the buffered lines to the file and flushes it. Throws IoError on failure.
  void flush();
  /// flush(), then closes the file (not standard output). Throws IoError on failure.
  void close();

  const std::string& path() const { return path_; }

 private:
  static constexpr std::size_t kBufferBytes = 1 << 16;
  void drain();

  std::string path_;
  std::FILE* file_ = nullptr;
  bool owns_file_ = false;
  std::vector<char> buffer_;
  std::size_t used_ = 0;
};

}  // namespace imutrack
