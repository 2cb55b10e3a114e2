#include "probe_command.hpp"

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli_values.hpp"
#include "imutrack/drivers/protocols/protocol_guess.hpp"
#include "imutrack/drivers/serial/serial_port.hpp"
#include "number_validators.hpp"

namespace imutrack {

namespace {

struct ProbeArguments {
  std::string device;
  double seconds = 1.0;
  // The usual rates, most common first: 115200 (most boards' default), 9600 (many WitMotion
  // boards ship at it), then the fast ones and the rest.
  std::vector<int> bauds{115200, 9600, 921600, 460800, 230400, 57600, 38400, 19200};
};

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

// What kind of port it is, when that changes what the baud rate means.
enum class PortKind { uart, pseudo_terminal, no_uart };

void report(const std::string& device, int baud, PortKind kind, const ProtocolGuess& g) {
  const char* how = kind == PortKind::pseudo_terminal ? " (a pseudo-terminal: any baud rate works)"
                    : kind == PortKind::no_uart
                        ? " (USB CDC-ACM or Bluetooth, no UART: any baud rate works)"
                        : "";
  const char* timing = g.device_clock              ? "with a device clock"
                       : kind == PortKind::no_uart ? "no device clock (times from the arrivals)"
                                                   : "no device clock (times from the bytes)";
  std::printf(
      "%s: %s at %d baud%s: %.1f%% of %llu bytes in %llu frames, %.1f samples/s (rate%s%s), %s\n",
      device.c_str(), g.protocol.c_str(), baud, how, 100.0 * g.decoded_share,
      static_cast<unsigned long long>(g.bytes), static_cast<unsigned long long>(g.frames),
      g.rate_hz, g.has_accel ? ", specific force" : "", g.has_mag ? ", field" : "", timing);
  std::printf("  imutrack run --device %s --protocol %s --baud %d\n", device.c_str(),
              g.protocol.c_str(), baud);
}

// Runs the command as its arguments say; the options above only fill them in.
int run_probe(ProbeArguments& a) {
  const std::string path = serial_port_path(a.device);
  const PortKind kind = is_pseudo_terminal(path)     ? PortKind::pseudo_terminal
                        : !bytes_paced_by_baud(path) ? PortKind::no_uart
                                                     : PortKind::uart;
  // A pseudo-terminal or a port without a UART has no baud rate: one listen tells all.
  const std::vector<int> bauds =
      kind == PortKind::uart ? a.bauds : std::vector<int>{a.bauds.front()};
  ProtocolGuess best;
  int best_baud = 0;
  std::uint64_t bytes = 0;
  for (const int baud : bauds) {
    const ProtocolGuess g = listen(a.device, baud, a.seconds);
    bytes += g.bytes;
    if (confident(g)) {
      report(a.device, baud, kind, g);
      return 0;
    }
    if (!g.protocol.empty() && g.samples > best.samples) best = g, best_baud = baud;
  }
  if (!best.protocol.empty()) {
    report(a.device, best_baud, kind, best);
    std::printf("  (only %.0f%% of the bytes decode: line noise, or a rate not tried)\n",
                100.0 * best.decoded_share);
    return 0;
  }
  std::fprintf(stderr,
               "imutrack probe: %s: nothing recognised: %llu bytes at %zu baud rate(s), none "
               "decodes as %s (ascii: MotionCal lines)%s\n",
               a.device.c_str(), static_cast<unsigned long long>(bytes), bauds.size(),
               cli::protocol_list().c_str(),
               bytes == 0 ? "; the device sent nothing: is it streaming?" : "");
  return 1;
}

}  // namespace

std::function<int()> add_probe_command(CLI::App& app) {
  auto a = std::make_shared<ProbeArguments>();
  CLI::App* cmd = app.add_subcommand(
      "probe", "Find the protocol and baud rate a device speaks, and what it sends");
  cmd->add_option("device", a->device, "Serial port path or usb:VID:PID[:SERIAL]")->required();
  cmd->add_option("--seconds", a->seconds, "Listening time at each baud rate, s (default 1)")
      ->check(cli::positive_number);
  cmd->add_option("--baud", a->bauds, "Baud rates to try, in order (default: the usual ones)")
      ->check(cli::positive_integer);
  return [a] { return run_probe(*a); };
}

}  // namespace imutrack
