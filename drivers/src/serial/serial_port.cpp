#include "imutrack/drivers/serial/serial_port.hpp"

#include <fcntl.h>
#include <libserialport.h>
#include <poll.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "imutrack/logs/io_error.hpp"

namespace imutrack {

namespace {

// Unix98 pty slaves have majors 136-143 (Documentation/admin-guide/devices.txt).
constexpr unsigned kFirstPtyMajor = 136, kLastPtyMajor = 143;
// USB vendor id of WCH (Nanjing Qinheng), whose USB-serial bridges include the CH340 (ch341
// driver) and the CDC-ACM CH9102 and CH34x.
constexpr const char* kWchVendorId = "1a86";

speed_t termios_speed(int baud) {
  switch (baud) {
    case 9600:
      return B9600;
    case 19200:
      return B19200;
    case 38400:
      return B38400;
    case 57600:
      return B57600;
    case 115200:
      return B115200;
    case 230400:
      return B230400;
    case 460800:
      return B460800;
    case 921600:
      return B921600;
    default:
      return B0;
  }
}

int wait_readable(int fd, double timeout_s) {
  pollfd p{fd, POLLIN, 0};
  const int ms = timeout_s <= 0 ? 0 : static_cast<int>(std::ceil(timeout_s * 1000));
  const int n = ::poll(&p, 1, ms);
  if (n <= 0) return n;
  if (p.revents & (POLLHUP | POLLERR | POLLNVAL) && !(p.revents & POLLIN)) return -2;
  return 1;
}

// Waits for the port, reads once with read_some() (a read(2)-like call: bytes, 0 at hang-up, or
// -1 with errno) and says what happened. Shared by both backends.
template <typename ReadSome>
ReadResult read_when_ready(int fd, double timeout_s, ReadSome&& read_some) {
  ReadResult r;
  // With no timeout the caller has polled already (the daemon's loop): read at once and save a
  // system call per chunk. Only for read_some() that fails with EAGAIN when nothing is there.
  if (timeout_s > 0) {
    const int ready = wait_readable(fd, timeout_s);
    if (ready == 0) return r;
    if (ready == -2) {
      r.status = ReadResult::gone;
      return r;
    }
  }
  errno = 0;
  const long n = read_some();
  r.host_time_s = host_monotonic_s();
  if (n > 0) {
    r.status = ReadResult::data;
    r.bytes = static_cast<std::size_t>(n);
  } else if (n == 0 || errno == EIO || errno == ENXIO || errno == ENODEV) {
    // Readable with nothing to read, or EIO: the other end of the pty closed, or the device
    // vanished (USB adapter unplugged).
    r.status = ReadResult::gone;
  } else if (errno == EAGAIN || errno == EINTR) {
    r.status = ReadResult::timeout;
  } else {
    r.status = ReadResult::error;
    r.message = std::string("read failed: ") + std::strerror(errno);
  }
  return r;
}

// The processes other than this one with the device open, as " (held by pid 1234, imutrack)",
// read from /proc as fuser does; empty where nothing can be seen (another user's processes).
std::string holders_of(const std::string& path) {
  char resolved[PATH_MAX];
  if (!::realpath(path.c_str(), resolved)) return {};
  const std::string device = resolved;
  std::string found;
  std::error_code ec;
  for (const auto& process : std::filesystem::directory_iterator("/proc", ec)) {
    const std::string pid = process.path().filename();
    if (pid.find_first_not_of("0123456789") != std::string::npos ||
        pid == std::to_string(::getpid())) {
      continue;
    }
    std::error_code fd_ec;
    for (const auto& fd : std::filesystem::directory_iterator(process.path() / "fd", fd_ec)) {
      std::error_code link_ec;
      if (std::filesystem::read_symlink(fd.path(), link_ec) != device) continue;
      std::ifstream comm(process.path() / "comm");
      std::string name;
      std::getline(comm, name);
      found += std::string(found.empty() ? "" : ", ") + "pid " + pid + " (" + name + ")";
      break;
    }
  }
  return found.empty() ? std::string() : " (held by " + found + ")";
}

// Holds the open port exclusively, or throws SerialPortBusy naming who does.
void hold_exclusively(int fd, const std::string& path) {
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    throw SerialPortBusy(path + ": in use by another program" + holders_of(path) +
                         ": one reader per port (each would get part of the bytes)");
  }
  ::ioctl(fd, TIOCEXCL);
}

// The end of describe()'s parenthesis: what kind of port, where that changes what the baud
// rate means.
std::string kind_of(const std::string& path, bool paced) {
  if (is_pseudo_terminal(path)) return ", pseudo-terminal)";
  return paced ? ")" : "; USB CDC-ACM or Bluetooth, bytes not paced by the baud rate)";
}

// Pseudo-terminals and tty devices through termios: raw, 8N1, no flow control.
class TermiosPort final : public ByteSource {
 public:
  TermiosPort(std::string path, int baud)
      : path_(std::move(path)), baud_(baud), paced_(bytes_paced_by_baud(path_)) {
    fd_ = ::open(path_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0 && errno == EBUSY) {
      throw SerialPortBusy(path_ + ": in use by another program" + holders_of(path_));
    }
    if (fd_ < 0) throw IoError::in_file(path_, std::string("cannot open: ") + std::strerror(errno));
    try {
      hold_exclusively(fd_, path_);
    } catch (const SerialPortBusy&) {
      ::close(fd_);
      throw;
    }
    termios t{};
    if (tcgetattr(fd_, &t) != 0) {
      const int e = errno;
      ::close(fd_);
      throw IoError::in_file(path_, std::string("not a terminal: ") + std::strerror(e));
    }
    cfmakeraw(&t);
    t.c_cflag |= CLOCAL | CREAD;
    t.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS);
    if (const speed_t s = termios_speed(baud); s != B0) {
      cfsetispeed(&t, s);
      cfsetospeed(&t, s);
    }
    tcsetattr(fd_, TCSANOW, &t);
  }
  ~TermiosPort() override { ::close(fd_); }

  ReadResult read(std::span<std::uint8_t> buffer, double timeout_s) override {
    return read_when_ready(fd_, timeout_s, [&] {
      return static_cast<long>(::read(fd_, buffer.data(), buffer.size()));
    });
  }
  int poll_fd() const override { return fd_; }
  std::string describe() const override {
    return path_ + " at " + std::to_string(baud_) + " baud (termios" + kind_of(path_, paced_);
  }
  double line_rate_baud() const override { return paced_ ? baud_ : 0.0; }

 private:
  std::string path_;
  int baud_;
  bool paced_;
  int fd_ = -1;
};

std::string sp_error(const std::string& what) {
  char* message = sp_last_error_message();
  std::string s = what + ": " + (message ? message : "unknown error");
  sp_free_error_message(message);
  return s;
}

class LibSerialPort final : public ByteSource {
 public:
  LibSerialPort(std::string path, int baud)
      : path_(std::move(path)), baud_(baud), paced_(bytes_paced_by_baud(path_)) {
    // libserialport 0.1.1 looks ports up in sysfs by their /dev name and does not follow links
    // (/dev/serial/by-id/..., udev names): resolve them first.
    char resolved[PATH_MAX];
    const std::string device = ::realpath(path_.c_str(), resolved) ? resolved : path_;
    if (sp_get_port_by_name(device.c_str(), &port_) != SP_OK) {
      throw IoError::in_file(path_, sp_error("no such serial port"));
    }
    if (sp_open(port_, SP_MODE_READ_WRITE) != SP_OK) {
      const bool busy = errno == EBUSY;
      const std::string e = sp_error("cannot open");
      sp_free_port(port_);
      if (busy) throw SerialPortBusy(path_ + ": in use by another program" + holders_of(path_));
      throw IoError::in_file(path_, e);
    }
    sp_get_port_handle(port_, &fd_);
    try {
      hold_exclusively(fd_, path_);
    } catch (const SerialPortBusy&) {
      sp_close(port_);
      sp_free_port(port_);
      throw;
    }
    const bool ok = sp_set_baudrate(port_, baud) == SP_OK && sp_set_bits(port_, 8) == SP_OK &&
                    sp_set_parity(port_, SP_PARITY_NONE) == SP_OK &&
                    sp_set_stopbits(port_, 1) == SP_OK &&
                    sp_set_flowcontrol(port_, SP_FLOWCONTROL_NONE) == SP_OK;
    if (!ok) {
      const std::string e = sp_error("cannot configure 8N1 at " + std::to_string(baud) + " baud");
      sp_close(port_);
      sp_free_port(port_);
      throw IoError::in_file(path_, e);
    }
  }
  ~LibSerialPort() override {
    sp_close(port_);
    sp_free_port(port_);
  }

  ReadResult read(std::span<std::uint8_t> buffer, double timeout_s) override {
    // sp_nonblocking_read gives bytes, 0 (also when nothing is there: so always wait for
    // readiness first, if only for an instant), or a negative sp_return with errno set.
    return read_when_ready(fd_, std::max(timeout_s, 1e-6), [&] {
      const int n = sp_nonblocking_read(port_, buffer.data(), buffer.size());
      return n < 0 ? -1L : static_cast<long>(n);
    });
  }
  int poll_fd() const override { return fd_; }
  std::string describe() const override {
    return path_ + " at " + std::to_string(baud_) + " baud (libserialport" + kind_of(path_, paced_);
  }
  double line_rate_baud() const override { return paced_ ? baud_ : 0.0; }

 private:
  std::string path_;
  int baud_;
  bool paced_;
  sp_port* port_ = nullptr;
  int fd_ = -1;
};

}  // namespace

bool is_pseudo_terminal(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || !S_ISCHR(st.st_mode)) return false;
  const unsigned m = major(st.st_rdev);
  return m >= kFirstPtyMajor && m <= kLastPtyMajor;
}

bool bytes_paced_by_baud(const std::string& path, const std::string& sysfs) {
  std::error_code e;
  const std::filesystem::path device = std::filesystem::weakly_canonical(path, e);
  const std::string name = (e ? std::filesystem::path(path) : device).filename().string();
  if (name.rfind("rfcomm", 0) == 0) return false;
  const std::filesystem::path interface =
      std::filesystem::path(sysfs) / "class/tty" / name / "device";
  const auto driver = std::filesystem::read_symlink(interface / "driver", e);
  if (e || driver.filename() != "cdc_acm") return true;
  // WCH's CH9102, CH342/3/4 and CH347 are USB-serial bridges (a UART) that enumerate as CDC-ACM;
  // WitMotion boards use them. The vendor is in the USB device's directory, the interface's parent.
  std::ifstream vendor(interface / ".." / "idVendor");
  std::string id;
  return vendor >> id && id == kWchVendorId;
}

std::vector<SerialPortInfo> list_serial_ports() {
  sp_port** ports = nullptr;
  if (sp_list_ports(&ports) != SP_OK) throw IoError(sp_error("cannot list serial ports"));
  std::vector<SerialPortInfo> out;
  for (sp_port** p = ports; *p; ++p) {
    SerialPortInfo info;
    info.path = sp_get_port_name(*p);
    if (const char* d = sp_get_port_description(*p)) info.description = d;
    if (sp_get_port_transport(*p) == SP_TRANSPORT_USB) {
      int vid = 0, pid = 0;
      if (sp_get_port_usb_vid_pid(*p, &vid, &pid) == SP_OK) info.usb_vid = vid, info.usb_pid = pid;
      if (const char* s = sp_get_port_usb_serial(*p)) info.serial_number = s;
      if (const char* s = sp_get_port_usb_manufacturer(*p)) info.manufacturer = s;
      if (const char* s = sp_get_port_usb_product(*p)) info.product = s;
    }
    out.push_back(std::move(info));
  }
  sp_free_port_list(ports);
  return out;
}

std::string resolve_usb_identity(const std::string& spec) {
  // usb:VID:PID[:SERIAL]
  const auto fail = [&spec](const std::string& why) { return IoError::in_file(spec, why); };
  const std::size_t a = spec.find(':', 4);
  if (spec.rfind("usb:", 0) != 0 || a == std::string::npos) {
    throw fail("expected usb:VID:PID[:SERIAL] with hexadecimal VID and PID");
  }
  const std::size_t b = spec.find(':', a + 1);
  char* end = nullptr;
  const long vid = std::strtol(spec.c_str() + 4, &end, 16);
  const bool vid_ok = end == spec.c_str() + a;
  const long pid = std::strtol(spec.c_str() + a + 1, &end, 16);
  const bool pid_ok = end == spec.c_str() + (b == std::string::npos ? spec.size() : b);
  if (!vid_ok || !pid_ok) throw fail("expected usb:VID:PID[:SERIAL] with hexadecimal VID and PID");
  const std::string serial = b == std::string::npos ? "" : spec.substr(b + 1);
  std::vector<std::string> matches;
  for (const auto& port : list_serial_ports()) {
    if (port.usb_vid == vid && port.usb_pid == pid &&
        (serial.empty() || port.serial_number == serial)) {
      matches.push_back(port.path);
    }
  }
  if (matches.empty()) throw fail("no serial port with that USB identity is connected");
  if (matches.size() > 1) {
    throw fail(std::to_string(matches.size()) + " ports match (" + matches[0] + ", " + matches[1] +
               "...): add the serial number, usb:VID:PID:SERIAL");
  }
  return matches[0];
}

std::string serial_port_path(const std::string& spec) {
  return spec.rfind("usb:", 0) == 0 ? resolve_usb_identity(spec) : spec;
}

std::unique_ptr<ByteSource> open_serial_port(const std::string& spec, int baud,
                                             SerialBackend backend) {
  const std::string path = serial_port_path(spec);
  if (backend == SerialBackend::automatic) {
    backend = is_pseudo_terminal(path) ? SerialBackend::termios : SerialBackend::libserialport;
  }
  if (backend == SerialBackend::termios) return std::make_unique<TermiosPort>(path, baud);
  return std::make_unique<LibSerialPort>(path, baud);
}

}  // namespace imutrack
