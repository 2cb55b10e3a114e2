#include "imutrack/drivers/emulated_imu.hpp"

#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <thread>

#include "imutrack/drivers/byte_source.hpp"
#include "imutrack/drivers/io_error.hpp"

namespace imutrack {

namespace {

void sleep_s(double s) {
  if (s > 0) std::this_thread::sleep_for(std::chrono::duration<double>(s));
}

// Sleeps until `deadline` (host monotonic seconds), waking at least every 50 ms to check stop.
bool sleep_until(double deadline, const std::atomic<bool>& stop) {
  for (;;) {
    if (stop.load()) return false;
    const double left = deadline - host_monotonic_s();
    if (left <= 0) return true;
    sleep_s(std::min(left, 0.05));
  }
}

}  // namespace

EmulatedImu::EmulatedImu(EmulatorOptions options, std::vector<ImuSample> samples)
    : options_(std::move(options)), samples_(std::move(samples)), rng_(options_.seed) {
  encoder_ = make_encoder(options_.protocol, options_.protocol_options);
  if (!encoder_) throw std::invalid_argument("unknown protocol \"" + options_.protocol + "\"");
  if (!(options_.speed > 0)) throw std::invalid_argument("speed must be positive");
  open_pty();
}

EmulatedImu::~EmulatedImu() {
  close_pty();
  if (!options_.link_path.empty()) ::unlink(options_.link_path.c_str());
}

void EmulatedImu::open_pty() {
  master_fd_ = posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC | O_NONBLOCK);
  if (master_fd_ < 0 || grantpt(master_fd_) != 0 || unlockpt(master_fd_) != 0) {
    throw IoError(std::string("emulator: cannot create a pseudo-terminal: ") +
                  std::strerror(errno));
  }
  slave_path_ = ptsname(master_fd_);
  // Raw on the device side too, so no line discipline rewrites the protocol's bytes.
  slave_hold_fd_ = ::open(slave_path_.c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC);
  termios t{};
  if (slave_hold_fd_ >= 0 && tcgetattr(slave_hold_fd_, &t) == 0) {
    cfmakeraw(&t);
    tcsetattr(slave_hold_fd_, TCSANOW, &t);
  }
  if (!options_.link_path.empty()) {
    ::unlink(options_.link_path.c_str());
    if (::symlink(slave_path_.c_str(), options_.link_path.c_str()) != 0) {
      throw IoError::in_file(options_.link_path, std::string("emulator: cannot create the link: ") +
                                                     std::strerror(errno));
    }
  }
}

void EmulatedImu::close_pty() {
  if (slave_hold_fd_ >= 0) ::close(slave_hold_fd_);
  if (master_fd_ >= 0) ::close(master_fd_);
  slave_hold_fd_ = master_fd_ = -1;
}

void EmulatedImu::send(std::vector<std::uint8_t>& bytes) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<int> flip(1, 255);
  std::size_t kept = 0;
  for (std::uint8_t b : bytes) {
    if (options_.drop_rate > 0 && u(rng_) < options_.drop_rate) {
      ++counters_.bytes_dropped;
      continue;
    }
    if (options_.corrupt_rate > 0 && u(rng_) < options_.corrupt_rate) {
      b = static_cast<std::uint8_t>(b ^ flip(rng_));
      ++counters_.bytes_corrupted;
    }
    bytes[kept++] = b;
  }
  std::size_t done = 0;
  while (done < kept) {
    const ssize_t n = ::write(master_fd_, bytes.data() + done, kept - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    if (errno == EINTR) continue;
    // A full pty buffer (the reader is behind) gets 100 ms to drain. A real UART would not wait
    // at all; the bytes that still do not fit are lost and counted, as they would be.
    if (errno == EAGAIN) {
      pollfd p{master_fd_, POLLOUT, 0};
      if (::poll(&p, 1, 100) > 0) continue;
    }
    counters_.bytes_unread += kept - done;
    break;
  }
  counters_.bytes_sent += done;
}

EmulatorCounters EmulatedImu::run(const std::atomic<bool>& stop) {
  if (samples_.empty()) return counters_;
  const double start = host_monotonic_s();
  double played_s = 0.0;  // sample time already played in earlier loops
  std::vector<std::uint8_t> bytes;
  bool disconnected = false;
  do {
    const double t0 = samples_.front().t_s;
    for (const ImuSample& sample : samples_) {
      const double due = start + (played_s + sample.t_s - t0) / options_.speed;
      if (!sleep_until(due, stop)) return counters_;
      if (options_.disconnect_after_s && !disconnected &&
          host_monotonic_s() - start >= *options_.disconnect_after_s) {
        disconnected = true;
        ++counters_.disconnects;
        close_pty();
        if (!options_.link_path.empty()) ::unlink(options_.link_path.c_str());
        if (!sleep_until(host_monotonic_s() + options_.reconnect_after_s, stop)) return counters_;
        open_pty();
      }
      ImuSample shifted = sample;
      shifted.t_s = played_s + sample.t_s - t0;
      bytes.clear();
      encoder_->encode(shifted, bytes);
      send(bytes);
      ++counters_.samples_sent;
    }
    played_s += samples_.back().t_s - t0 +
                (samples_.size() > 1 ? (samples_.back().t_s - samples_.front().t_s) /
                                           static_cast<double>(samples_.size() - 1)
                                     : 0.0);
  } while (options_.loop && !stop.load());
  drain(stop);
  return counters_;
}

void EmulatedImu::drain(const std::atomic<bool>& stop) {
  // Closing the pty hangs it up, which discards bytes the reader has not taken yet. A device that
  // finished sending is not unplugged that instant: wait (up to 1 s) until the reader's queue has
  // stayed empty for 30 ms. Once is not enough: written bytes reach that queue a moment later,
  // from the kernel's flip buffer.
  const double deadline = host_monotonic_s() + 1.0;
  int empty_checks = 0;
  while (slave_hold_fd_ >= 0 && !stop.load() && host_monotonic_s() < deadline && empty_checks < 3) {
    int queued = 0;
    if (::ioctl(slave_hold_fd_, FIONREAD, &queued) != 0) break;
    empty_checks = queued == 0 ? empty_checks + 1 : 0;
    sleep_s(0.01);
  }
}

}  // namespace imutrack
