// Which protocol and baud rate a serial port speaks: the port is listened to at each baud rate in
// turn (once, for a port without a UART), every decoder reads the bytes (protocol_guess.hpp),
// and the first rate a protocol decodes confidently wins, else the best guess of all. What
// `imutrack probe` reports and `imutrack run` without --protocol starts with.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "imutrack/drivers/protocols/protocol_guess.hpp"

namespace imutrack {

/// What the baud rate means on a port.
enum class PortKind {
  uart,             ///< the bytes come at the baud rate: it must be found
  pseudo_terminal,  ///< any baud rate works
  no_uart,          ///< USB CDC-ACM or Bluetooth: any baud rate works
};

/// The usual rates, most common first: 115200 (most boards' default), 9600 (many WitMotion
/// boards ship at it), then the fast ones and the rest.
inline const std::vector<int> kUsualBauds{115200, 9600,  921600, 460800,
                                          230400, 57600, 38400,  19200};

struct PortProbe {
  PortKind kind = PortKind::uart;
  ProtocolGuess guess;            ///< protocol empty: nothing recognised
  int baud = 0;                   ///< where the guess was heard
  bool confident = false;         ///< 10 samples or more from 90% of the bytes or more
  std::uint64_t bytes_heard = 0;  ///< at every rate tried
  std::size_t rates_tried = 0;
};

/// Called before each rate is listened to, with the rate and its place in the list (from 0).
using ProbeProgress = std::function<void(int baud, std::size_t index, std::size_t count)>;

/// Listens to device at each of bauds for seconds (once if the port has no UART), stopping at
/// the first confident guess. Throws IoError naming the device if it cannot be opened or goes.
PortProbe probe_port(const std::string& device, const std::vector<int>& bauds, double seconds,
                     const ProbeProgress& progress = {});

}  // namespace imutrack
