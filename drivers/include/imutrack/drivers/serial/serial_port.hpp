// Serial ports. A port is opened by path (/dev/ttyUSB0), or by USB identity
// (usb:VID:PID[:SERIAL], hex VID and PID), which names the same adapter across replugs whatever
// ttyUSBn it gets. The port is set to 8N1 with no flow control.
//
// Two backends:
//   * libserialport for real ports;
//   * plain termios for pseudo-terminals (socat, ser2net, the emulator). libserialport 0.1.1
//     refuses ptys: its lookup needs a /sys/class/tty entry, and its open fails on the
//     modem-control ioctl (TIOCMGET gives ENOTTY).
// describe() says which backend a port uses.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "imutrack/drivers/serial/byte_source.hpp"
#include "imutrack/logs/io_error.hpp"

namespace imutrack {

enum class SerialBackend { automatic, libserialport, termios };

/// A port another process holds (see open_serial_port).
class SerialPortBusy : public IoError {
 public:
  using IoError::IoError;
};

/// Opens a port. `automatic` picks termios for pseudo-terminals and libserialport otherwise.
/// The port is held exclusively while open: an advisory lock (flock) that a second imutrack
/// meets even as root, and TIOCEXCL, which refuses other programs' opens (but root's). Throws
/// SerialPortBusy naming the holder when another process has the port (from /proc, where it can
/// tell), IoError naming the port and the reason otherwise (not found, permission denied, ...).
std::unique_ptr<ByteSource> open_serial_port(const std::string& spec, int baud,
                                             SerialBackend backend = SerialBackend::automatic);

/// True if path names a pseudo-terminal (after following symbolic links).
bool is_pseudo_terminal(const std::string& path);

/// Whether a UART sends the port's bytes at the baud rate set on it. False for a USB CDC-ACM
/// device (the cdc_acm driver: /dev/ttyACMn, a microcontroller's own USB) and a Bluetooth RFCOMM
/// link (/dev/rfcommN): both ignore the baud rate and hand over a frame as fast as their link
/// goes, so a frame's bytes say nothing of when it began. True otherwise: USB-serial bridges
/// (FTDI, CH340, CP210x, and WCH's CH9102 and CH34x, which use cdc_acm), native UARTs,
/// pseudo-terminals (whose writer is trusted to pace them, as the emulator does) and ports sysfs
/// does not know. `sysfs` is the sysfs mount, for tests.
bool bytes_paced_by_baud(const std::string& path, const std::string& sysfs = "/sys");

struct SerialPortInfo {
  std::string path;         ///< /dev/ttyUSB0
  std::string description;  ///< libserialport's description
  std::optional<int> usb_vid, usb_pid;
  std::string serial_number, manufacturer, product;
};

/// The serial ports libserialport can see. Throws IoError if enumeration fails.
std::vector<SerialPortInfo> list_serial_ports();

/// Resolves usb:VID:PID[:SERIAL] to the path of the one matching port. Throws IoError if no port,
/// or more than one, matches.
std::string resolve_usb_identity(const std::string& spec);

/// The path a port spec names: a path as it is, usb:VID:PID[:SERIAL] resolved (which throws as
/// resolve_usb_identity does).
std::string serial_port_path(const std::string& spec);

}  // namespace imutrack
