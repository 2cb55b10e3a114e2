#include "watch_command.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "cli_values.hpp"
#include "imutrack/daemon/device_message.hpp"
#include "imutrack/daemon/estimate_message.hpp"
#include "imutrack/daemon/protocol_client.hpp"
#include "imutrack/logs/io_error.hpp"
#include "imutrack/tracker/status_names.hpp"
#include "number_validators.hpp"
#include "shown_units.hpp"

namespace imutrack {

namespace {

using Clock = std::chrono::steady_clock;

struct WatchArguments {
  std::string address = "127.0.0.1:2948";
  double rate_hz = 4;  ///< estimates a second the daemon sends
  int count = 0;       ///< stop after this many estimates; 0: never
  double seconds = 0;  ///< stop after this long; 0: never
  bool json = false;   ///< pass the daemon's lines through
};

// One screen: the estimate (ATT) and what the daemon last said of its device (DEVICE).
std::string render(const std::string& address, const daemon::EstimateMessage& att,
                   const std::optional<daemon::DeviceMessage>& device) {
  char text[2048];
  std::string s;
  const auto line = [&](const char* format, auto... values) {
    std::snprintf(text, sizeof text, format, values...);
    s += text;
    s += '\n';
  };
  const auto or_unknown = [](const std::string& v) { return v.empty() ? std::string("?") : v; };
  std::string where = "device ?";
  if (device) {
    where = "device " + or_unknown(device->path) + " (" + or_unknown(device->protocol) + "), " +
            (device->connected ? "connected" : "not connected");
  }
  line("imutrack watch %s    %s", address.c_str(), where.c_str());
  line("time    %12.3f s     rate %8.2f Hz    mode %s", att.time_s, device ? device->rate_hz : NAN,
       device ? or_unknown(device->mode).c_str() : "?");
  line("roll    %9.2f deg    pitch %8.2f deg    yaw %8.2f deg", att.roll_deg, att.pitch_deg,
       att.yaw_deg);
  line("q       w %9.6f  x %9.6f  y %9.6f  z %9.6f", att.q.w(), att.q.x(), att.q.y(), att.q.z());
  const Eigen::Vector3d omega = att.omega_rad_s * cli::kDegPerRad,
                        bias = att.bias_rad_s * cli::kDegPerRad;
  line("omega   x %9.3f  y %9.3f  z %9.3f deg/s", omega.x(), omega.y(), omega.z());
  line("bias    x %9.3f  y %9.3f  z %9.3f deg/s  (1 sigma %.3f)", bias.x(), bias.y(), bias.z(),
       cli::shown_deg_s(att.bias_sigma_rad_s));
  line("accel and field disagree by   inclination %6.2f deg   heading %7.2f deg",
       att.inclination_error_deg, att.heading_error_deg);
  line("gyro scale error learned about the vertical   %+7.3f %%", 100 * att.scale_error);
  line("status  %u: %s", att.status, status_names(att.status).c_str());
  if (device) {
    const auto n = [](std::uint64_t v) { return static_cast<unsigned long long>(v); };
    line(
        "samples %llu   reconnects %llu   out of order %llu   frames %llu   checksum errors "
        "%llu   bytes skipped %llu",
        n(device->samples), n(device->reconnects), n(device->out_of_order), n(device->frames),
        n(device->checksum_errors), n(device->bytes_skipped));
    line("clients %llu   dropped lines %llu   recording %s", n(device->clients),
         n(device->dropped_lines), device->record.empty() ? "off" : device->record.c_str());
  }
  return s;
}

int run_watch(const WatchArguments& a) {
  const bool terminal = ::isatty(STDOUT_FILENO) != 0 && !a.json;
  const auto start = Clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  const auto done = [&](int shown) {
    return (a.count > 0 && shown >= a.count) || (a.seconds > 0 && elapsed() >= a.seconds);
  };
  int shown = 0;
  bool said_waiting = false;
  char watch[96];
  std::snprintf(watch, sizeof watch, "?WATCH={\"enable\":true,\"rate\":%g};\n", a.rate_hz);
  while (!done(shown)) {
    std::unique_ptr<daemon::ProtocolClient> client;
    try {
      client = std::make_unique<daemon::ProtocolClient>(a.address, 0, 1.0);
      client->send(watch);
      said_waiting = false;
    } catch (const IoError& e) {
      // The daemon is not (or no longer) there: say so once, and keep trying.
      if (!said_waiting) std::fprintf(stderr, "imutrack watch: %s; retrying\n", e.what());
      said_waiting = true;
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      continue;
    }
    std::optional<daemon::DeviceMessage> device;
    double next_device_poll = 0;
    double last_line = elapsed();
    try {
      while (!done(shown)) {
        if (elapsed() >= next_device_poll) {
          client->send("?DEVICE;\n");
          // Every second; every tenth of one while the report has no sample yet (a daemon that
          // just started knows its mode and rate only from the first samples).
          const bool has_samples = device && device->samples > 0;
          next_device_poll = elapsed() + (has_samples ? 1.0 : 0.1);
        }
        const std::string text = client->line(0.2);
        if (text.empty()) {
          // Silence for long after asking for the device every second: the daemon is gone.
          if (elapsed() - last_line > 3.0) throw IoError(a.address + ": the daemon went quiet");
          continue;
        }
        last_line = elapsed();
        if (a.json) {
          std::printf("%s\n", text.c_str());
          std::fflush(stdout);
          if (text.find("\"class\":\"ATT\"") != std::string::npos) ++shown;
          continue;
        }
        const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
        if (auto report = daemon::read_device_message(j)) device = std::move(report);
        const std::optional<daemon::EstimateMessage> att = daemon::read_estimate_message(j);
        if (!att || j["class"] != "ATT") continue;
        const std::string screen = render(a.address, *att, device);
        // On a terminal, home the cursor and clear below: the block is redrawn in place.
        std::printf("%s%s%s", terminal ? "\x1b[H\x1b[J" : "", screen.c_str(), terminal ? "" : "\n");
        std::fflush(stdout);
        ++shown;
      }
    } catch (const IoError& e) {
      std::fprintf(stderr, "imutrack watch: %s; reconnecting\n", e.what());
      said_waiting = true;
    }
  }
  return 0;
}

}  // namespace

std::function<int()> add_watch_command(CLI::App& app) {
  auto a = std::make_shared<WatchArguments>();
  CLI::App* cmd = app.add_subcommand(
      "watch", "Show a running daemon's live orientation, rates, flags and device state");
  cmd->add_option("ADDR", a->address, "The daemon's address: HOST:PORT, [IPV6]:PORT or unix:PATH")
      ->default_str("127.0.0.1:2948");
  cmd->add_option("--rate", a->rate_hz, "Estimates a second to ask the daemon for")
      ->check(cli::positive_number)
      ->default_val(a->rate_hz);
  cmd->add_option("--count", a->count, "Stop after this many estimates (default: never)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--seconds", a->seconds, "Stop after this long, seconds (default: never)")
      ->check(cli::positive_number);
  cmd->add_flag("--json", a->json, "Pass the daemon's JSON lines through, one per line");
  return [a] { return run_watch(*a); };
}

}  // namespace imutrack
