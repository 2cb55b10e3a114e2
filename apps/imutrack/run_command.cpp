#include "run_command.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <csignal>
#include <memory>
#include <optional>

#include "cli_values.hpp"
#include "config_values.hpp"
#include "imutrack/calibration/apply_calibration.hpp"
#include "imutrack/calibration/calibration_file.hpp"
#include "imutrack/daemon/daemon.hpp"
#include "imutrack/daemon/listen_address.hpp"
#include "imutrack/daemon/service_manager.hpp"
#include "imutrack/logs/io_error.hpp"
#include "imutrack/logs/option_error.hpp"
#include "mqtt_options.hpp"
#include "number_validators.hpp"
#include "probe_command.hpp"
#include "tracking_options.hpp"
#include "web_options.hpp"

namespace imutrack {

namespace {

daemon::Daemon* g_daemon = nullptr;
void on_stop_signal(int) {
  if (g_daemon) g_daemon->stop();
}
void on_hangup(int) {
  if (g_daemon) g_daemon->reopen_recordings();
}

struct RunArguments {
  daemon::DaemonConfig config;
  std::string config_file;
  std::string log_level = "info";
  std::string bias;
  std::string calibration;
  cli::TrackingOptions tracking;
  std::string integrator = "first";
  std::string socket_mode = "0660";  ///< octal, as given
  cli::WebOptions web;
  cli::MqttOptions mqtt;
  CLI::App* cmd = nullptr;  ///< what was given on the command line, for the config file
};

// Keys of the TOML file: the long flags' names, with '_' for '-' (log_level, tau_accel), each
// checked as its flag is.
void apply_config_file(const std::string& path, CLI::App& cmd, RunArguments& a) {
  const toml::table t = cli::parse_config_file(path);
  for (auto&& [key, value] : t) {
    const std::string at = path + ":" + std::to_string(value.source().begin.line);
    if (cli::apply_tracking_config_key(key.str(), value, cmd, a.tracking, at)) continue;
    if (!cli::apply_config_value(cmd, path, key.str(), value)) {
      throw cli::UsageError("--config: " + at + ": unknown key \"" + std::string(key.str()) +
                            "\" (expected the long names of run's flags)");
    }
  }
}

// No protocol given: the device is probed once, as `imutrack probe` does (at --baud alone if it
// was given), and what was found is used, and said; nothing found is an error with the probe's
// report. A device that is not there yet cannot be probed: then --protocol is needed.
void probe_for_protocol(RunArguments& a) {
  const std::string& device = a.config.device;
  const std::vector<int> bauds =
      a.cmd->count("--baud") > 0 ? std::vector<int>{a.config.baud} : kUsualBauds;
  PortProbe probe;
  try {
    probe = cli::probe_with_progress(device, bauds, 1.0);
  } catch (const IoError& e) {
    throw IoError(std::string(e.what()) +
                  "; without --protocol the device is probed for one, so it must be there (or "
                  "give --protocol, and the daemon waits for it)");
  }
  if (probe.guess.protocol.empty()) {
    throw IoError("no --protocol given, and probing found none: " +
                  cli::nothing_recognised(device, probe));
  }
  std::fprintf(stderr, "no --protocol given; probed %s", cli::probe_report(device, probe).c_str());
  a.config.protocol = probe.guess.protocol;
  a.config.baud = probe.baud;
}

// Runs the daemon as its arguments say; the options below only fill them in.
int run_daemon(RunArguments& a) {
  if (!a.config_file.empty()) apply_config_file(a.config_file, *a.cmd, a);
  if (a.cmd->count("--integrator")) {
    a.config.tracker.integrator =
        a.integrator == "second" ? IntegratorOrder::second : IntegratorOrder::first;
  }
  a.config.socket_mode = static_cast<unsigned>(std::stoul(a.socket_mode, nullptr, 8));
  cli::finish_tracking_options(a.tracking);
  if (a.config.device.empty())
    throw cli::UsageError("--device is required (or device in --config)");
  if (a.config.protocol.empty()) probe_for_protocol(a);
  if (!a.bias.empty()) {
    a.config.tracker.gyro_bias_rad_s =
        cli::parse_vector3("--bias", a.bias, "three numbers bx,by,bz in rad/s");
  }
  if (!a.calibration.empty()) {
    const Calibration cal = read_calibration_file(a.calibration);
    if (!corrects_a_sensor(cal)) {
      throw cli::UsageError("--calibration: " + a.calibration +
                            " has no gyro, accel or mag section");
    }
    apply_calibration(cal, a.config.tracker);
    a.config.calibration_path = a.calibration;
  }
  // Logs to stderr, coloured only on a terminal.
  auto logger = spdlog::stderr_color_mt("imutrack");
  spdlog::set_default_logger(logger);
  spdlog::set_level(spdlog::level::from_str(a.log_level));
  spdlog::set_pattern("%Y-%m-%d %H:%M:%S.%e %^%l%$ %v");

  // Socket activation: systemd's socket is used instead of --listen.
  a.config.listen_fd = daemon::take_socket_from_service_manager();
  // The sinks first: a bad --http or --mqtt stops the daemon before it listens or records. They
  // outlive the daemon, which feeds them until it is destroyed.
  const auto view = cli::start_web_view(a.web);
  const auto publisher = cli::start_mqtt_publisher(a.mqtt);
  std::optional<daemon::Daemon> daemon_holder;
  try {
    daemon_holder.emplace(a.config);
  } catch (const OptionError& e) {
    throw cli::UsageError(
        e.spelled([](std::string_view field) { return "--" + std::string(field); }));
  }
  daemon::Daemon& d = *daemon_holder;
  if (view) {
    d.add_live_sink(*view.sink);
    spdlog::info("web view on {}", view.where);
  }
  if (publisher) {
    d.add_live_sink(*publisher.sink);
    spdlog::info("publishing to {}", publisher.where);
  }
  g_daemon = &d;
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  std::signal(SIGHUP, on_hangup);
  std::signal(SIGPIPE, SIG_IGN);
  const int status = d.run();
  g_daemon = nullptr;
  return status;
}

}  // namespace

std::function<int()> add_run_command(CLI::App& app) {
  auto a = std::make_shared<RunArguments>();
  auto& c = a->config;
  CLI::App* cmd = app.add_subcommand("run", "Run the daemon next to a serial IMU");
  a->cmd = cmd;
  std::string* integrator = &a->integrator;
  std::string* socket_mode = &a->socket_mode;
  cmd->add_option("--device", c.device, "Serial port path or usb:VID:PID[:SERIAL]");
  cli::add_protocol_option(*cmd, c.protocol,
                           "Protocol the device speaks (default: the device is probed for it, "
                           "as imutrack probe does)");
  cmd->add_option("--baud", c.baud,
                  "Baud rate; on a UART it also times the samples of a device without a clock")
      ->default_val(115200)
      ->check(cli::positive_integer);
  cmd->add_option("--columns", c.protocol_options.ascii_columns, "ascii line layout");
  cmd->add_option("--listen", c.listen,
                  "Address for clients: HOST:PORT (default 127.0.0.1:2948), [IPV6]:PORT or "
                  "unix:PATH")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            try {
              daemon::parse_listen_address(text);
            } catch (const std::invalid_argument& e) {
              return e.what();
            }
            return {};
          },
          "ADDRESS"));
  cmd->add_option("--max-clients", c.max_clients,
                  "Most clients at once; one more is told so and closed (default 256)")
      ->check(cli::positive_integer);
  cmd->add_option("--socket-mode", *socket_mode,
                  "Permission bits of a unix: socket, octal, whatever the umask (default 0660)")
      ->check(cli::octal_mode);
  cli::add_web_options(*cmd, a->web, "127.0.0.1:2949");
  cli::add_mqtt_options(*cmd, a->mqtt);
  cmd->add_option("--record", c.record_path,
                  "Write the decoded samples to this sample log (or, NAME.mcap, the samples "
                  "and estimates as ROS 2 messages in an MCAP file)");
  cmd->add_option("--capture", c.capture_path, "Write the received bytes to this raw capture");
  cmd->add_option("--state-file", c.state_path,
                  "Keep what the tracker learns about the sensor (gyro bias, noise, scale) here: "
                  "started from when it fits this device and calibration, saved at stop");
  cmd->add_option("--bias", a->bias, "Gyro bias bx,by,bz in rad/s")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            try {
              cli::parse_vector3("--bias", text, "three numbers bx,by,bz in rad/s");
            } catch (const cli::UsageError& e) {
              return std::string(e.what()).substr(std::string("--bias: ").size());
            }
            return {};
          },
          "BX,BY,BZ"));
  cmd->add_option("--calibration", a->calibration,
                  "Calibration file (imutrack calibrate): gyro = matrix · (raw − bias)");
  cli::add_integrator_option(*cmd, *integrator);
  a->tracking.params = &c.tracker;
  cli::add_tracking_options(*cmd, a->tracking);
  cmd->add_option("--config", a->config_file, "TOML file with the same keys as these flags");
  cmd->add_option("--log-level", a->log_level, "trace, debug, info, warn, error or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));

  return [a] { return run_daemon(*a); };
}

}  // namespace imutrack
