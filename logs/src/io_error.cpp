#include <cstdio>

#include "imutrack/logs/io_error.hpp"

namespace imutrack {

IoError IoError::in_file(std::string_view file, std::string_view what) {
  return IoError(std::string(file) + ": " + std::string(what));
}

IoError IoError::at_line(std::string_view file, std::size_t line, std::string_view what) {
  return IoError(std::string(file) + ":" + std::to_string(line) + ": " + std::string(what));
}

IoError IoError::at_field(std::string_view file, std::size_t line, std::size_t column_index,
                          std::string_view column_name, std::string_view what) {
  return at_line(file, line,
                 "column " + std::to_string(column_index + 1) + " (" + std::string(column_name) +
                     "): " + std::string(what));
}

std::string quote_field(std::string_view field) {
  constexpr std::size_t kMaxShown = 40;
  std::string out = "\"";
  for (std::size_t i = 0; i < field.size() && i < kMaxShown; ++i) {
    const auto c = static_cast<unsigned char>(field[i]);
    if (c < 0x20 || c == 0x7f || c == '"' || c == '\\') {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  if (field.size() > kMaxShown) out += "...";
  out += '"';
  return out;
}

void refuse_impossible_path(std::string_view path) {
  const std::size_t nul = path.find('\0');
  if (nul == std::string_view::npos) return;
  std::string shown(path.substr(0, nul));
  throw IoError::in_file(shown + "\\0" + std::string(path.substr(nul + 1)),
                         "the path holds a NUL byte: no file has such a name");
}

}  // namespace imutrack
