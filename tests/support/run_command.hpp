// Runs the imutrack executable as a user would, capturing its exit status and output.
#pragma once

#include <string>

namespace imutrack::testing {

struct CommandResult {
  int exit_code = -1;
  std::string out;  ///< standard output
  std::string err;  ///< standard error
};

/// Runs `imutrack ARGS` through the shell (ARGS is shell text) with stdin from /dev/null.
CommandResult run_imutrack(const std::string& args);
/// Runs any shell text the same way (a checker such as python3 -c '...').
CommandResult run_command(const std::string& shell_text);
/// Runs `imutrack ARGS` with standard error on a pseudo-terminal, as a user at a terminal sees
/// it (standard output to a file): err holds what the terminal received.
CommandResult run_imutrack_on_terminal(const std::string& args);

}  // namespace imutrack::testing
