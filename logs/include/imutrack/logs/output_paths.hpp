// Outputs that would destroy an input (`replay -o LOG LOG` would truncate the log it is about to
// read): every command that writes files checks its outputs against its inputs before it opens
// anything.
#pragma once

#include <initializer_list>
#include <string>
#include <string_view>

namespace imutrack {

/// Throws OptionError (naming the output by `name`: a field, or a flag) when `output` is the same
/// file as one of `inputs`, by any spelling, symbolic or hard link. Empty paths and "-" (standard
/// input or output) are no files.
void refuse_output_over_input(std::string_view name, const std::string& output,
                              std::initializer_list<std::string_view> inputs);

}  // namespace imutrack
