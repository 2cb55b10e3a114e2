#include "imutrack/logs/option_error.hpp"

#include <algorithm>

namespace imutrack {

namespace {

// A field's name: lower-case letters, digits, '_' and '.' (a path or a value the problem quotes
// that happens to hold braces is left as it is).
bool is_field_name(std::string_view text) {
  return !text.empty() && std::all_of(text.begin(), text.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '.';
  });
}

std::string spell_fields(std::string_view field, std::string_view problem,
                         const OptionError::Spelling& spell) {
  std::string text = spell(field) + ": ";
  std::size_t at = 0;
  for (std::size_t open = problem.find('{'); open != std::string_view::npos;
       open = problem.find('{', open + 1)) {
    const std::size_t close = problem.find('}', open);
    if (close == std::string_view::npos) break;
    const std::string_view name = problem.substr(open + 1, close - open - 1);
    if (!is_field_name(name)) continue;
    text += problem.substr(at, open - at);
    text += spell(name);
    at = close + 1;
  }
  return text += problem.substr(at);
}

}  // namespace

OptionError::OptionError(std::string field, std::string problem)
    : std::invalid_argument(
          spell_fields(field, problem, [](std::string_view f) { return std::string(f); })),
      field_(std::move(field)),
      problem_(std::move(problem)) {}

std::string OptionError::spelled(const Spelling& spell) const {
  return spell_fields(field_, problem_, spell);
}

}  // namespace imutrack
