// A progress line for long work, on standard error when it is a terminal (and nothing when it is
// not: a script or a log keeps only the results): "LABEL 3/9 (33%), about 12 s left", redrawn
// at most 5 times a second, cleared when the work is done. Thread-safe: a batch's workers report
// as they finish.
#pragma once

#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>
#include <string_view>

namespace imutrack::cli {

class TerminalProgress {
 public:
  /// total: the units the work has (logs, samples, passes); 0 if not known.
  TerminalProgress(std::string label, std::uint64_t total);
  ~TerminalProgress();
  TerminalProgress(const TerminalProgress&) = delete;
  TerminalProgress& operator=(const TerminalProgress&) = delete;

  /// done units of total; the time left is estimated from the rate so far.
  void update(std::uint64_t done);
  /// A new stage of the work, with its own label and total.
  void restart(std::string label, std::uint64_t total);
  /// A stage without a count: its text alone.
  void say(std::string_view text);
  /// Clears the line (also done by the destructor).
  void finish();
  bool shown() const { return terminal_; }

 private:
  void draw(std::uint64_t done);

  std::mutex mutex_;
  std::string label_;
  std::uint64_t total_;
  bool terminal_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace imutrack::cli
