// The one exception type of imutrack's I/O boundaries. Its message is a complete, one-line
// diagnostic that names the file (and line and column when there is one) and says what was
// expected, e.g. "walk.csv:12: column 3 (gy): expected a number, got \"1.2.3\"". The per-sample
// path of the tracker never throws; readers and writers do, with this.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace imutrack {

class IoError : public std::runtime_error {
 public:
  explicit IoError(const std::string& message) : std::runtime_error(message) {}

  /// "file: what"
  static IoError in_file(std::string_view file, std::string_view what);
  /// "file:line: what"
  static IoError at_line(std::string_view file, std::size_t line, std::string_view what);
  /// "file:line: column N (name): what" (N counts from 1)
  static IoError at_field(std::string_view file, std::size_t line, std::size_t column_index,
                          std::string_view column_name, std::string_view what);
};

/// Quotes a field for a diagnostic, shortened to 40 characters, with control bytes escaped.
std::string quote_field(std::string_view field);

/// Throws IoError for a path no file can have: one with a NUL byte (a C string would end there,
/// and another file be opened). Every reader and writer of imutrack's files calls it.
void refuse_impossible_path(std::string_view path);

}  // namespace imutrack
