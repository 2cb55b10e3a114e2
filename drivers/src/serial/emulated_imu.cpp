#include "imutrack/drivers/serial/emulated_imu.hpp"

#include <fcntl.h>
#include <poll.h>
#include <stdlib.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <numbers>
#include <stdexcept>
#include <thread>

#include "imutrack/drivers/serial/byte_source.hpp"
#include "imutrack/logs/io_error.hpp"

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

void EmulatedImu::note_lateness(double due_s) {
  const double late_s = host_monotonic_s() - due_s;
  counters_.most_late_s = std::max(counters_.most_late_s, late_s);
  if (options_.keep_true_times && late_s > 0.5e-3) late_writes_.push_back({due_s, late_s});
}

void EmulatedImu::flush_adapter() {
  if (adapter_.empty()) return;
  if (options_.jitter_s > 0) {
    sleep_s(std::uniform_real_distribution<double>(0.0, options_.jitter_s)(rng_));
  }
  send(adapter_);
  adapter_.clear();
}

// Bytes the sensor puts on the wire at `due`. A UART at options_.baud sends them one by one; the
// adapter forwards them when a packet is full or its latency timer runs out (in wait_until()).
// Without an adapter the frame is written when its last byte has left the UART (a native port),
// or at once without a baud rate (a USB CDC device, which has no UART).
bool EmulatedImu::deliver(std::vector<std::uint8_t>& bytes, double due,
                          const std::atomic<bool>& stop) {
  const double byte_s = options_.baud > 0 ? 10.0 / options_.baud : 0.0;
  if (options_.adapter_latency_s <= 0) {
    wire_free_s_ = std::max(wire_free_s_, due) + byte_s * static_cast<double>(bytes.size());
    if (byte_s > 0 && !sleep_until(wire_free_s_, stop)) return false;
    note_lateness(wire_free_s_);
    send(bytes);
    return true;
  }
  for (const std::uint8_t b : bytes) {
    wire_free_s_ = std::max(wire_free_s_, due) + byte_s;
    wire_.push_back({b, wire_free_s_});
  }
  return true;
}

bool EmulatedImu::wait_until(double deadline, const std::atomic<bool>& stop) {
  const double never = 1e300;
  while (options_.adapter_latency_s > 0) {
    // The next event: a packet filling up, or the latency timer of the bytes it holds.
    const std::size_t room = options_.adapter_packet_bytes - adapter_.size();
    const double full_s = wire_.size() >= room ? wire_[room - 1].arrives_s : never;
    const double timer_from_s = !adapter_.empty()
                                    ? adapter_timer_start_s_
                                    : (!wire_.empty() ? wire_.front().arrives_s : never);
    const double next_s = std::min(full_s, timer_from_s + options_.adapter_latency_s);
    if (next_s > deadline) break;
    if (!sleep_until(next_s, stop)) return false;
    note_lateness(next_s);
    if (adapter_.empty() && !wire_.empty()) adapter_timer_start_s_ = wire_.front().arrives_s;
    while (!wire_.empty() && wire_.front().arrives_s <= next_s &&
           adapter_.size() < options_.adapter_packet_bytes) {
      adapter_.push_back(wire_.front().value);
      wire_.pop_front();
    }
    flush_adapter();
  }
  return sleep_until(deadline, stop);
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
      // The sensor's own clock says sample.t_s; a crystal running fast reaches it earlier.
      const double sensor_s = (played_s + sample.t_s - t0) / options_.speed;
      const double ppm = options_.crystal_ppm + options_.crystal_drift_ppm *
                                                    std::sin(2 * std::numbers::pi * sensor_s / 240);
      const double due = start + sensor_s / (1.0 + 1e-6 * ppm);
      if (!wait_until(due, stop)) return counters_;
      if (options_.disconnect_after_s && !disconnected &&
          host_monotonic_s() - start >= *options_.disconnect_after_s) {
        disconnected = true;
        ++counters_.disconnects;
        adapter_.clear();  // what the adapter held goes with it
        wire_.clear();
        close_pty();
        if (!options_.link_path.empty()) ::unlink(options_.link_path.c_str());
        if (!sleep_until(host_monotonic_s() + options_.reconnect_after_s, stop)) return counters_;
        open_pty();
      }
      ImuSample shifted = sample;
      shifted.t_s = played_s + sample.t_s - t0;
      if (options_.clock_jump_at_s && shifted.t_s >= *options_.clock_jump_at_s) {
        shifted.t_s += options_.clock_jump_s;
      }
      bytes.clear();
      encoder_->encode(shifted, bytes);
      if (options_.keep_true_times) true_times_s_.push_back(due);
      if (!deliver(bytes, due, stop)) return counters_;
      ++counters_.samples_sent;
    }
    played_s += samples_.back().t_s - t0 +
                (samples_.size() > 1 ? (samples_.back().t_s - samples_.front().t_s) /
                                           static_cast<double>(samples_.size() - 1)
                                     : 0.0);
  } while (options_.loop && !stop.load());
  // The last bytes reach the adapter as the UART sends them and leave with its packet or its
  // latency timer, as all the others did (sent at once, the last sample came in early).
  if (options_.adapter_latency_s > 0 && !wire_.empty()) {
    if (!wait_until(wire_.back().arrives_s + options_.adapter_latency_s, stop)) return counters_;
  }
  for (const WireByte& b : wire_) adapter_.push_back(b.value);
  wire_.clear();
  flush_adapter();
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
