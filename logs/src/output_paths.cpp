#include "imutrack/logs/output_paths.hpp"

#include <filesystem>
#include <stdexcept>
#include <system_error>

#include "imutrack/logs/option_error.hpp"

namespace imutrack {

namespace {

bool names_a_file(std::string_view path) {
  return !path.empty() && path != "-";
}

}  // namespace

void refuse_output_over_input(std::string_view name, const std::string& output,
                              std::initializer_list<std::string_view> inputs) {
  if (!names_a_file(output)) return;
  for (const std::string_view input : inputs) {
    if (!names_a_file(input)) continue;
    // equivalent() compares device and inode, so it sees through links and spellings; a file that
    // does not exist yet (the usual output) is no input.
    std::error_code ec;
    if (std::filesystem::equivalent(output, std::filesystem::path(input), ec) && !ec) {
      throw OptionError(std::string(name),
                        output + " is the input " + std::string(input) +
                            ": writing it would destroy it; choose another output");
    }
  }
}

}  // namespace imutrack
