#include "imutrack/drivers/serial/port_probe.hpp"

#include "imutrack/drivers/serial/serial_port.hpp"
#include "imutrack/logs/io_error.hpp"

namespace imutrack {

namespace {

ProtocolGuess listen(const std::string& device, int baud, double seconds) {
  auto port = open_serial_port(device, baud);
  ProtocolSniffer sniffer;
  std::vector<std::uint8_t> buffer(4096);
  const double start = host_monotonic_s();
  while (host_monotonic_s() - start < seconds) {
    const ReadResult r = port->read(buffer, 0.1);
    if (r.status == ReadResult::data) {
      sniffer.feed(std::span(buffer).first(r.bytes), r.host_time_s);
    } else if (r.status == ReadResult::gone || r.status == ReadResult::error) {
      throw IoError::in_file(device, r.status == ReadResult::gone ? "went away" : r.message);
    }
  }
  return sniffer.best(seconds);
}

bool confident(const ProtocolGuess& g) {
  return !g.protocol.empty() && g.samples >= 10 && g.decoded_share >= 0.9;
}

PortKind kind_of(const std::string& path) {
  if (is_pseudo_terminal(path)) return PortKind::pseudo_terminal;
  return bytes_paced_by_baud(path) ? PortKind::uart : PortKind::no_uart;
}

}  // namespace

PortProbe probe_port(const std::string& device, const std::vector<int>& bauds, double seconds,
                     const ProbeProgress& progress) {
  PortProbe probe;
  probe.kind = kind_of(serial_port_path(device));
  // A pseudo-terminal or a port without a UART has no baud rate: one listen tells all.
  const std::vector<int> rates =
      probe.kind == PortKind::uart ? bauds : std::vector<int>{bauds.front()};
  for (std::size_t k = 0; k < rates.size(); ++k) {
    if (progress) progress(rates[k], k, rates.size());
    const ProtocolGuess g = listen(device, rates[k], seconds);
    probe.bytes_heard += g.bytes;
    ++probe.rates_tried;
    if (confident(g)) {
      probe.guess = g, probe.baud = rates[k], probe.confident = true;
      return probe;
    }
    if (!g.protocol.empty() && g.samples > probe.guess.samples)
      probe.guess = g, probe.baud = rates[k];
  }
  return probe;
}

}  // namespace imutrack
