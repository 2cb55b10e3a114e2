#include "terminal_progress.hpp"

#include <unistd.h>

#include <cstdio>
#include <utility>

namespace imutrack::cli {

namespace {
constexpr auto kRedrawEvery = std::chrono::milliseconds(200);
}  // namespace

TerminalProgress::TerminalProgress(std::string label, std::uint64_t total)
    : label_(std::move(label)),
      total_(total),
      terminal_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()) {}

TerminalProgress::~TerminalProgress() {
  finish();
}

void TerminalProgress::update(std::uint64_t done) {
  if (!terminal_) return;
  const std::lock_guard lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  const bool last = total_ > 0 && done >= total_;  // always shown: the work is done
  if (drawn_ && now - last_draw_ < kRedrawEvery && !last) return;
  last_draw_ = now;
  draw(done);
}

void TerminalProgress::restart(std::string label, std::uint64_t total) {
  const std::lock_guard lock(mutex_);
  label_ = std::move(label);
  total_ = total;
  start_ = std::chrono::steady_clock::now();
  if (terminal_) draw(0);
}

void TerminalProgress::say(std::string_view text) {
  if (!terminal_) return;
  const std::lock_guard lock(mutex_);
  std::fprintf(stderr, "\r\033[K%.*s", static_cast<int>(text.size()), text.data());
  std::fflush(stderr);
  drawn_ = true;
}

void TerminalProgress::draw(std::uint64_t done) {
  const double elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (total_ == 0) {
    std::fprintf(stderr, "\r\033[K%s %llu", label_.c_str(), static_cast<unsigned long long>(done));
  } else {
    const double share = static_cast<double>(done) / static_cast<double>(total_);
    std::fprintf(stderr, "\r\033[K%s %llu/%llu (%.0f%%)", label_.c_str(),
                 static_cast<unsigned long long>(done), static_cast<unsigned long long>(total_),
                 100.0 * share);
    if (done > 0 && done < total_ && elapsed_s > 1.0)
      std::fprintf(stderr, ", about %.0f s left", elapsed_s * (1.0 - share) / share);
  }
  std::fflush(stderr);
  drawn_ = true;
}

void TerminalProgress::finish() {
  const std::lock_guard lock(mutex_);
  if (terminal_ && drawn_) std::fprintf(stderr, "\r\033[K");
  drawn_ = false;
}

}  // namespace imutrack::cli
