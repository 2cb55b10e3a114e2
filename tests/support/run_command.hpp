// Runs the imutrack executable as a user would, capturing its exit status and output.
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

namespace imutrack::testing {

struct CommandResult {
  int exit_code = -1;
  std::string out;  ///< standard output
  std::string err;  ///< standard error
};

/// Runs `imutrack ARGS` through the shell (ARGS is shell text) with stdin from /dev/null.
CommandResult run_imutrack(const std::string& args);
/// Runs any shell text the same way (a checker such as python3 -c '...'). What is still running
/// after timeout_s, background jobs included, is killed, and the result says so (exit 124): a
/// test that hangs fails with its output instead of holding the suite.
CommandResult run_command(const std::string& shell_text, double timeout_s = 120);
/// Runs `imutrack ARGS` with standard error on a pseudo-terminal, as a user at a terminal sees
/// it (standard output to a file): err holds what the terminal received.
CommandResult run_imutrack_on_terminal(const std::string& args);

/// Shell text that polls the shell `condition` every 10 ms until it holds, at most timeout_s.
std::string shell_wait_until(const std::string& condition, double timeout_s = 10);
/// Shell text that waits until `path` exists (a pty link, a socket, a file a process writes), at
/// most timeout_s: the event, not a guess at how long it takes.
std::string shell_wait_for_file(const std::string& path, double timeout_s = 10);
/// Shell text that waits until the file at `path` holds `text` (a log line), at most timeout_s.
std::string shell_wait_for_text(const std::string& path, const std::string& text,
                                double timeout_s = 10);

/// Starts `imutrack ARGS` (each a whole argument, no shell) in the background, its standard
/// output and error to `log_path`; returns its pid.
pid_t start_imutrack(const std::vector<std::string>& args,
                     const std::string& log_path = "/dev/null");
/// Stops a process (SIGTERM) and waits for its end; returns its exit status (-1 if a signal ended
/// it; 0 for one that is not this process's child, once it has ended). One that has not ended
/// timeout_s after the SIGTERM is killed, and -2 returned.
int stop_process(pid_t pid, double timeout_s = 30);

/// A process stopped (stop_process) when this goes out of scope, however the test ends: a failed
/// assertion leaves no daemon or emulator behind.
class ScopedProcess {
 public:
  explicit ScopedProcess(pid_t pid) : pid_(pid) {}
  ScopedProcess(const ScopedProcess&) = delete;
  ScopedProcess& operator=(const ScopedProcess&) = delete;
  ~ScopedProcess() { stop(); }
  pid_t pid() const { return pid_; }
  /// Stops it now: its exit status, as stop_process's (0 if it was stopped already).
  int stop() {
    const int status = pid_ > 0 ? stop_process(pid_) : 0;
    pid_ = -1;
    return status;
  }

 private:
  pid_t pid_;
};

}  // namespace imutrack::testing
