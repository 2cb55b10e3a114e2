// A numeric CSV table, the shape of every imutrack log: optional "# key: value" metadata lines, one
// header line naming the columns, then one row of numbers per line. Blank lines and further "#"
// lines are skipped. A UTF-8 byte order mark before the first line and CRLF line ends are read
// as nothing. Numbers are C-locale decimals; "nan", "inf" and "-inf" are numbers too (a
// truth file marks missing samples with nan). Plain or gzip input (see LineSource).
//
// Every error names the file, the line and, for a bad field, the column by number and name.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "imutrack/logs/io_error.hpp"
#include "imutrack/logs/line_source.hpp"

namespace imutrack {

class CsvTableReader {
 public:
  /// Opens path and reads the metadata and header. `what` describes the expected content for the
  /// diagnostics ("a sample log with columns t_s,gx,gy,gz,...").
  CsvTableReader(std::string path, std::string_view what);

  const std::string& path() const { return lines_.path(); }
  const std::vector<std::string>& columns() const { return columns_; }
  const std::vector<std::pair<std::string, std::string>>& metadata() const { return metadata_; }

  std::optional<std::size_t> find_column(std::string_view name) const;
  /// The column's index; throws IoError naming the header line and the missing column.
  std::size_t require_column(std::string_view name) const;

  /// Parses the next row into values (one per column, values.size() == columns().size()).
  /// false at the end of the table. A last row without a newline is not a row: it is where a
  /// writer was cut off (a number in it may be cut short and still parse), so the table ends
  /// before it, and cut_last_row() says so.
  bool next_row(std::span<double> values);

  /// Only these columns are parsed by next_row() (others may hold anything, text included, and
  /// leave their values as they were); every column when never called.
  void parse_only(const std::vector<std::size_t>& columns);

  /// After the end: a one-line diagnostic naming the file and line if the table ended before a
  /// cut last row that was not read; empty otherwise.
  std::string cut_last_row() const;

  /// Line number of the header line.
  std::size_t header_line() const { return header_line_; }
  /// Line number of the row last read (for diagnostics raised by the caller).
  std::size_t line_number() const { return lines_.line_number(); }

  /// An IoError about a field of the row last read.
  IoError field_error(std::size_t column, std::string_view what) const;

 private:
  LineSource lines_;
  std::string what_;
  std::vector<std::string> columns_;
  std::vector<std::pair<std::string, std::string>> metadata_;
  std::size_t header_line_ = 0;
  std::size_t cut_row_line_ = 0;  ///< line of the unterminated last row, 0: none
  std::vector<char> parsed_;      ///< per column, whether next_row() parses it; empty: all
};

/// The rule that every log's time column follows: finite, and increasing (strictly, or at least
/// not decreasing). check() throws the IoError naming the row's line and the column.
class TimeColumnOrder {
 public:
  enum class Rule { strictly_increasing, non_decreasing };
  explicit TimeColumnOrder(Rule rule) : rule_(rule) {}
  void check(const CsvTableReader& table, std::size_t column, double t_s);

 private:
  Rule rule_;
  double previous_t_s_ = 0.0;
  bool has_previous_ = false;
};

}  // namespace imutrack
