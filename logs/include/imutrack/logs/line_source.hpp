// Lines of a text file, plain or gzip-compressed (detected from the content, not the name), or of
// standard input ("-"). Reads in large blocks; lines are views into its buffer, valid until the
// next call. Both "\n" and "\r\n" end a line.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace imutrack {

class LineSource {
 public:
  /// Longest line accepted, bytes; a longer one is an error (a binary file fed by mistake).
  static constexpr std::size_t kMaxLineBytes = 1 << 20;

  /// Opens path ("-" for standard input). Throws IoError naming the file if it cannot be opened.
  explicit LineSource(std::string path);
  ~LineSource();
  LineSource(const LineSource&) = delete;
  LineSource& operator=(const LineSource&) = delete;

  /// The next line without its terminator; false at the end of the file. Throws IoError on a read
  /// or decompression error, or on a line longer than kMaxLineBytes.
  bool next(std::string_view& line);

  /// 1-based number of the line last returned by next().
  std::size_t line_number() const { return line_number_; }
  /// True if the line last returned ended at the end of the file without a newline: the last
  /// line of a file whose writer was cut off, or of a file saved without a final newline.
  bool line_unterminated() const { return unterminated_; }
  const std::string& path() const { return path_; }

 private:
  bool refill();

  std::string path_;
  struct GzFile;
  std::unique_ptr<GzFile> file_;
  std::vector<char> buffer_;
  std::size_t begin_ = 0;  ///< first unread byte in buffer_
  std::size_t end_ = 0;    ///< one past the last valid byte in buffer_
  bool eof_ = false;
  bool unterminated_ = false;
  std::size_t line_number_ = 0;
};

}  // namespace imutrack
