#include "support/run_command.hpp"

#include <sys/wait.h>

#include <cstdlib>

#include "support/temp_dir.hpp"

namespace imutrack::testing {

CommandResult run_imutrack(const std::string& args) {
  return run_command(std::string(IMUTRACK_BINARY) + " " + args);
}

CommandResult run_command(const std::string& shell_text) {
  TempDir dir;
  const std::string out = dir.file("stdout"), err = dir.file("stderr");
  const std::string command = "( " + shell_text + " ) </dev/null >" + out + " 2>" + err;
  const int status = std::system(command.c_str());
  CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_file(out);
  r.err = read_file(err);
  return r;
}

}  // namespace imutrack::testing
