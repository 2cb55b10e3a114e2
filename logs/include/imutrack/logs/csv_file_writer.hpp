// Buffered output of whole lines to an OutputFile (a command's output, a recording, or standard
// output for "-"). Bytes reach the file only at line boundaries, in one write(2) of whole lines,
// so whatever happens to the writer -- an error later in the input, an exception, a kill -9 --
// the file never ends in a cut line.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "imutrack/logs/output_file.hpp"

namespace imutrack {

class CsvFileWriter {
 public:
  /// Opens path as mode says (see OutputFile), or standard output for "-". Throws IoError.
  explicit CsvFileWriter(std::string path, OutputMode mode = OutputMode::replace);
  explicit CsvFileWriter(OutputFile file);
  /// Without close(): a replace output is abandoned (the path keeps what it had); a recording or
  /// standard output gets the buffered lines (errors here are lost: call close() to see them).
  ~CsvFileWriter();
  CsvFileWriter(const CsvFileWriter&) = delete;
  CsvFileWriter& operator=(const CsvFileWriter&) = delete;

  /// Space for one line of at most max_bytes; write it, then commit_line(end).
  char* begin_line(std::size_t max_bytes);
  /// Ends the line begun with begin_line at `end` (one past its last character, newline excluded).
  void commit_line(char* end);
  void write_line(std::string_view line);

  /// Hands the buffered lines to the OS. Throws IoError on failure.
  void flush();
  /// flush(), then closes the file, renaming a replace output into place. Throws IoError.
  void close();

  /// Where the lines go (for a recording: the free name chosen).
  const std::string& path() const { return file_.path(); }

 private:
  static constexpr std::size_t kBufferBytes = 1 << 16;

  OutputFile file_;
  bool closed_ = false;
  bool keep_on_destruction_;  ///< a recording or stdout: what was buffered is written at the end
  std::vector<char> buffer_;
  std::size_t used_ = 0;
};

}  // namespace imutrack
