// A value of an options struct that cannot be used, named by the struct's own field: libraries
// speak their own words, and whoever filled the struct spells the field its way (the command
// line as its flag, Python as its keyword). The problem may name other fields as {field}, spelled
// the same way ("{truth_output_path} needs {truth_path}").
#pragma once

#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace imutrack {

class OptionError : public std::invalid_argument {
 public:
  /// How a caller spells a field: "output_path" → "-o" (the command line), "output" (Python).
  using Spelling = std::function<std::string(std::string_view field)>;

  OptionError(std::string field, std::string problem);

  const std::string& field() const { return field_; }
  const std::string& problem() const { return problem_; }
  /// "FIELD: PROBLEM" with the field and the fields in braces spelled by `spell`. what() is
  /// this with the fields' own names.
  std::string spelled(const Spelling& spell) const;

 private:
  std::string field_, problem_;
};

}  // namespace imutrack
