#include "imutrack/logs/csv_table_reader.hpp"

#include <cmath>
#include <cstring>
#include <string>

#include "imutrack/logs/csv_numbers.hpp"

namespace imutrack {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

bool is_blank(std::string_view line) {
  return trim(line).empty();
}

bool parse_field(std::string_view field, double& value) {
  return parse_number(trim(field), value);
}

}  // namespace

CsvTableReader::CsvTableReader(std::string file_path, std::string_view what)
    : lines_(std::move(file_path)), what_(what) {
  std::string_view line;
  for (bool first = true;; first = false) {
    if (!lines_.next(line)) {
      throw IoError::in_file(lines_.path(), "no header line: expected " + what_);
    }
    // Spreadsheet programs start their CSV with a UTF-8 byte order mark.
    if (first && line.starts_with("\xEF\xBB\xBF")) line.remove_prefix(3);
    if (is_blank(line)) continue;
    if (line.front() != '#') break;
    // "# key: value"; a "#" line without a colon is a plain comment.
    line.remove_prefix(1);
    if (const auto colon = line.find(':'); colon != std::string_view::npos) {
      metadata_.emplace_back(trim(line.substr(0, colon)), trim(line.substr(colon + 1)));
    }
  }
  header_line_ = lines_.line_number();
  for (std::size_t start = 0;;) {
    const std::size_t comma = line.find(',', start);
    columns_.emplace_back(trim(line.substr(start, comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    double ignored;
    if (columns_[i].empty() || parse_field(columns_[i], ignored)) {
      throw IoError::at_line(
          path(), header_line_,
          "expected a header line naming the columns (" + what_ + "), got " + quote_field(line));
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (columns_[j] == columns_[i]) {
        throw IoError::at_line(path(), header_line_,
                               "column " + quote_field(columns_[i]) + " appears twice");
      }
    }
  }
}

std::optional<std::size_t> CsvTableReader::find_column(std::string_view name) const {
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    if (columns_[i] == name) return i;
  }
  return std::nullopt;
}

std::size_t CsvTableReader::require_column(std::string_view name) const {
  if (auto i = find_column(name)) return *i;
  throw IoError::at_line(path(), header_line_,
                         "missing column " + quote_field(name) + ": expected " + what_);
}

IoError CsvTableReader::field_error(std::size_t column, std::string_view what) const {
  return IoError::at_field(path(), lines_.line_number(), column, columns_.at(column), what);
}

bool CsvTableReader::next_row(std::span<double> values) {
  std::string_view line;
  do {
    if (!lines_.next(line)) return false;
  } while (is_blank(line) || line.front() == '#');
  if (lines_.line_unterminated()) {
    cut_row_line_ = lines_.line_number();
    return false;
  }

  // One scan of the row: a plain number is parsed where it starts and must end at a comma or
  // the row's end; anything else (spaces around it, nan, a bad field) takes parse_field's path.
  const char* p = line.data();
  const char* const end = p + line.size();
  std::size_t column = 0;
  for (;; ++column) {
    const bool wanted = column < values.size() && (parsed_.empty() || parsed_[column]);
    const char* stop = wanted ? parse_plain_number(p, end, values[column]) : nullptr;
    if (stop == nullptr || (stop != end && *stop != ',')) {
      stop = static_cast<const char*>(std::memchr(p, ',', static_cast<std::size_t>(end - p)));
      if (stop == nullptr) stop = end;
      const std::string_view field(p, static_cast<std::size_t>(stop - p));
      if (wanted && !parse_field(field, values[column])) {
        throw field_error(column, field.empty() ? "expected a number, got an empty field"
                                                : "expected a number, got " + quote_field(field));
      }
    }
    if (stop == end) break;
    p = stop + 1;
  }
  ++column;
  if (column != columns_.size()) {
    throw IoError::at_line(path(), lines_.line_number(),
                           "expected " + std::to_string(columns_.size()) + " fields (" +
                               std::to_string(columns_.size()) + " columns in the header), got " +
                               std::to_string(column));
  }
  return true;
}

void CsvTableReader::parse_only(const std::vector<std::size_t>& columns) {
  parsed_.assign(columns_.size(), 0);
  for (const std::size_t c : columns) parsed_.at(c) = 1;
}

std::string CsvTableReader::cut_last_row() const {
  if (cut_row_line_ == 0) return {};
  return IoError::at_line(path(), cut_row_line_,
                          "the last row has no newline, as where a writer was cut off: not read "
                          "(end the file with a newline to have it read)")
      .what();
}

void TimeColumnOrder::check(const CsvTableReader& table, std::size_t column, double t_s) {
  if (!std::isfinite(t_s)) throw table.field_error(column, "expected a finite time in seconds");
  if (has_previous_) {
    const bool ordered =
        rule_ == Rule::strictly_increasing ? t_s > previous_t_s_ : t_s >= previous_t_s_;
    if (!ordered) {
      throw table.field_error(
          column, "time " + format_shortest(t_s) + " s is " +
                      (rule_ == Rule::strictly_increasing ? "not after" : "before") +
                      " the previous row's " + format_shortest(previous_t_s_) + " s: time must " +
                      (rule_ == Rule::strictly_increasing ? "increase" : "not decrease"));
    }
  }
  previous_t_s_ = t_s;
  has_previous_ = true;
}

}  // namespace imutrack
