#include "capture_command.hpp"

#include <atomic>
#include <csignal>
#include <cstdio>
#include <memory>

#include "cli_values.hpp"
#include "imutrack/drivers/serial/raw_capture.hpp"
#include "imutrack/drivers/serial/serial_port.hpp"
#include "imutrack/logs/io_error.hpp"
#include "imutrack/logs/utc_time.hpp"

namespace imutrack {

namespace {
std::atomic<bool> g_stop{false};
void request_stop(int) {
  g_stop.store(true);
}

struct CaptureArguments {
  std::string device, output, protocol;
  int baud = 115200;
  double duration_s = 0.0;
};

// Runs the command as its arguments say; the options above only fill them in.
int run_capture(CaptureArguments& a) {
  auto port = open_serial_port(a.device, a.baud);
  std::vector<std::pair<std::string, std::string>> metadata{{"device", a.device},
                                                            {"baud", std::to_string(a.baud)},
                                                            {"protocol", a.protocol},
                                                            {"start", utc_now_iso8601()}};
  // No UART paced a USB CDC device's bytes: decode must not bound its samples by them.
  if (port->line_rate_baud() == 0.0) metadata.emplace_back("bytes_paced", "no");
  CaptureWriter writer(a.output, metadata);
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);
  // A recording: an existing file is never overwritten, the next free name is taken instead.
  std::fprintf(stderr, "capturing %s into %s\n", port->describe().c_str(), writer.path().c_str());
  const double start = host_monotonic_s();
  double last_flush = start;
  std::uint64_t bytes = 0;
  std::vector<std::uint8_t> buffer(4096);
  while (!g_stop && (a.duration_s <= 0 || host_monotonic_s() - start < a.duration_s)) {
    const ReadResult r = port->read(buffer, 0.1);
    if (r.status == ReadResult::data) {
      writer.write(std::span(buffer).first(r.bytes), r.host_time_s);
      bytes += r.bytes;
    } else if (r.status == ReadResult::gone) {
      std::fprintf(stderr, "%s went away\n", a.device.c_str());
      break;
    } else if (r.status == ReadResult::error) {
      writer.flush();
      throw IoError::in_file(a.device, r.message);
    }
    if (host_monotonic_s() - last_flush >= 1.0) {  // at most a second lost in a crash
      writer.flush();
      last_flush = host_monotonic_s();
    }
  }
  writer.flush();
  std::fprintf(stderr, "captured %llu bytes\n", static_cast<unsigned long long>(bytes));
  return 0;
}

}  // namespace

std::function<int()> add_capture_command(CLI::App& app) {
  auto a = std::make_shared<CaptureArguments>();
  CLI::App* cmd = app.add_subcommand(
      "capture", "Record the raw bytes of a serial device, with their receive times");
  cmd->add_option("--device", a->device, "Serial port path, or usb:VID:PID[:SERIAL]")->required();
  cmd->add_option("-o,--output", a->output, "Raw capture to write")->required();
  cmd->add_option("--baud", a->baud, "Baud rate")->default_val(115200);
  cli::add_protocol_option(*cmd, a->protocol, "Protocol, recorded in the capture's header");
  cmd->add_option("--duration", a->duration_s, "Stop after this many seconds (default: on Ctrl-C)");

  return [a] { return run_capture(*a); };
}

}  // namespace imutrack
