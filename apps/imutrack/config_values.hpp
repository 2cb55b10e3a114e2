// A TOML config file's keys are the long names of a command's flags ('_' for '-'), and each value
// goes through the flag's own conversion and validators, so the file accepts exactly what the
// command line does and refuses the rest with the file, line and key: `baud = "fast"`,
// `max_gap = -1`, `log_level = "verbose"` are errors, never silently ignored.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <string_view>

#include <toml++/toml.h>

namespace imutrack::cli {

/// Parses a config file; throws UsageError naming the file and line of a syntax error, or a path
/// that is not a readable regular file.
toml::table parse_config_file(const std::string& path);

/// Sets the flag named by key from value, unless the flag was given on the command line (which
/// wins). The TOML type must match the flag's (an integer for an integer flag, a number for a
/// number, a string for text; a text flag taking a list, such as --bias, also takes an array of
/// numbers). Returns false if cmd has no such flag. Throws UsageError naming file, line and key.
bool apply_config_value(CLI::App& cmd, const std::string& path, std::string_view key,
                        const toml::node& value);

}  // namespace imutrack::cli
