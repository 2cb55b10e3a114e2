#include "probe_command.hpp"

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli_values.hpp"
#include "imutrack/drivers/protocols/protocol_guess.hpp"
#include "number_validators.hpp"
#include "terminal_progress.hpp"

namespace imutrack {

namespace {

struct ProbeArguments {
  std::string device;
  double seconds = 1.0;
  std::vector<int> bauds = kUsualBauds;
};

// Runs the command as its arguments say; the options above only fill them in.
int run_probe(ProbeArguments& a) {
  const PortProbe probe = cli::probe_with_progress(a.device, a.bauds, a.seconds);
  if (probe.guess.protocol.empty()) {
    std::fprintf(stderr, "imutrack probe: %s\n", cli::nothing_recognised(a.device, probe).c_str());
    return 1;
  }
  std::fputs(cli::probe_report(a.device, probe).c_str(), stdout);
  return 0;
}

}  // namespace

namespace cli {

PortProbe probe_with_progress(const std::string& device, const std::vector<int>& bauds,
                              double seconds) {
  TerminalProgress line("", 0);  // cleared when it goes out of scope
  return probe_port(device, bauds, seconds, [&](int baud, std::size_t k, std::size_t count) {
    if (count > 1) {
      line.say("listening to " + device + " at " + std::to_string(baud) + " baud (" +
               std::to_string(k + 1) + " of " + std::to_string(count) + ")");
    }
  });
}

std::string probe_report(const std::string& device, const PortProbe& probe) {
  const ProtocolGuess& g = probe.guess;
  const char* how = probe.kind == PortKind::pseudo_terminal
                        ? " (a pseudo-terminal: any baud rate works)"
                    : probe.kind == PortKind::no_uart
                        ? " (USB CDC-ACM or Bluetooth, no UART: any baud rate works)"
                        : "";
  const char* timing = g.device_clock ? "with a device clock"
                       : probe.kind == PortKind::no_uart
                           ? "no device clock (times from the arrivals)"
                           : "no device clock (times from the bytes)";
  char text[1024];
  int n = std::snprintf(
      text, sizeof text,
      "%s: %s at %d baud%s: %.1f%% of %llu bytes in %llu frames, %.1f samples/s (rate%s%s), %s\n"
      "  imutrack run --device %s --protocol %s --baud %d\n",
      device.c_str(), g.protocol.c_str(), probe.baud, how, 100.0 * g.decoded_share,
      static_cast<unsigned long long>(g.bytes), static_cast<unsigned long long>(g.frames),
      g.rate_hz, g.has_accel ? ", specific force" : "", g.has_mag ? ", field" : "", timing,
      device.c_str(), g.protocol.c_str(), probe.baud);
  if (!probe.confident && n > 0 && static_cast<std::size_t>(n) < sizeof text) {
    std::snprintf(text + n, sizeof text - static_cast<std::size_t>(n),
                  "  (only %.0f%% of the bytes decode: line noise, or a rate not tried)\n",
                  100.0 * g.decoded_share);
  }
  return text;
}

std::string nothing_recognised(const std::string& device, const PortProbe& probe) {
  return device + ": nothing recognised: " + std::to_string(probe.bytes_heard) + " bytes at " +
         std::to_string(probe.rates_tried) + " baud rate(s), none decodes as " + protocol_list() +
         " (ascii: MotionCal lines)" +
         (probe.bytes_heard == 0 ? "; the device sent nothing: is it streaming?" : "");
}

}  // namespace cli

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
