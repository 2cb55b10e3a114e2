#include "support/run_command.hpp"

#include <poll.h>
#include <pty.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>

#include "support/temp_dir.hpp"

namespace imutrack::testing {

CommandResult run_imutrack(const std::string& args) {
  return run_command(std::string(IMUTRACK_BINARY) + " " + args);
}

CommandResult run_command(const std::string& shell_text, double timeout_s) {
  TempDir dir;
  const std::string out = dir.file("stdout"), err = dir.file("stderr");
  const std::string script = dir.write("script.sh", shell_text + "\n");
  // timeout(1) runs the script in a process group of its own and signals the whole group.
  const std::string command = "timeout -k 5 " + std::to_string(timeout_s) + " /bin/sh " + script +
                              " </dev/null >" + out + " 2>" + err;
  const int status = std::system(command.c_str());
  CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_file(out);
  r.err = read_file(err);
  if (r.exit_code == 124 || r.exit_code == 137) {
    r.err += "\n(still running after " + std::to_string(timeout_s) + " s: killed)\n";
  }
  return r;
}

CommandResult run_imutrack_on_terminal(const std::string& args) {
  TempDir dir;
  const std::string out = dir.file("stdout");
  int terminal = -1;
  const pid_t pid = ::forkpty(&terminal, nullptr, nullptr, nullptr);
  if (pid == 0) {
    // The child's standard streams are the pty's; standard output goes to a file instead.
    const std::string command = std::string(IMUTRACK_BINARY) + " " + args + " >" + out;
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  CommandResult r;
  char buffer[4096];
  for (ssize_t n; (n = ::read(terminal, buffer, sizeof buffer)) > 0;) r.err.append(buffer, n);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ::close(terminal);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_file(out);
  return r;
}

std::string shell_wait_until(const std::string& condition, double timeout_s) {
  const int polls = static_cast<int>(timeout_s * 100);
  return "n=0; until " + condition + " || [ $n -ge " + std::to_string(polls) +
         " ]; do sleep 0.01; n=$((n+1)); done; ";
}

std::string shell_wait_for_file(const std::string& path, double timeout_s) {
  return shell_wait_until("[ -e '" + path + "' ]", timeout_s);
}

std::string shell_wait_for_text(const std::string& path, const std::string& text,
                                double timeout_s) {
  return shell_wait_until("grep -qF -- '" + text + "' '" + path + "' 2>/dev/null", timeout_s);
}

pid_t start_imutrack(const std::vector<std::string>& args, const std::string& log_path) {
  std::vector<std::string> argv_text{IMUTRACK_BINARY};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::freopen(log_path.c_str(), "w", stdout);
    ::dup2(::fileno(stdout), STDERR_FILENO);
    std::vector<char*> argv;
    for (auto& a : argv_text) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    std::_Exit(127);
  }
  return pid;
}

int stop_process(pid_t pid, double timeout_s) {
  // The process's end as an event: a pidfd is readable once it has exited.
  // (Through syscall(): glibc 2.36's <sys/pidfd.h> declares pidfd_open without C linkage.)
  const int ended = static_cast<int>(::syscall(SYS_pidfd_open, pid, 0));
  ::kill(pid, SIGTERM);
  pollfd p{ended, POLLIN, 0};
  const bool in_time = ended < 0 || ::poll(&p, 1, static_cast<int>(timeout_s * 1000)) > 0;
  if (ended >= 0) ::close(ended);
  if (!in_time) ::kill(pid, SIGKILL);
  int status = 0;
  const bool child = ::waitpid(pid, &status, 0) == pid;
  if (!in_time) return -2;
  if (!child) return 0;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace imutrack::testing
