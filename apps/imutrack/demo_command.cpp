#include "demo_command.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "cli_values.hpp"
#include "imutrack/daemon/daemon.hpp"
#include "imutrack/daemon/device_message.hpp"
#include "imutrack/daemon/estimate_message.hpp"
#include "imutrack/daemon/protocol_client.hpp"
#include "imutrack/drivers/serial/emulated_imu.hpp"
#include "imutrack/logs/io_error.hpp"
#include "imutrack/logs/sample_log_reader.hpp"
#include "imutrack/tracker/status_names.hpp"
#include "number_validators.hpp"
#include "share_data.hpp"
#include "shown_units.hpp"
#include "web_options.hpp"

namespace imutrack {

namespace {

struct DemoArguments {
  std::string from = cli::share_data_path("recordings/xio_fusion/sensor_data.csv.gz");
  std::string protocol = "mip";
  double seconds = 5.0;
  double start_s = 12.5;  ///< the default recording rests until 12.9 s: start near its motion
  std::string listen = "127.0.0.1:0";  ///< where the daemon listens (port 0: any free one)
  cli::WebOptions web;
  CLI::Option* seconds_option = nullptr;
};

std::atomic<bool> g_interrupted{false};
void on_interrupt(int) {
  g_interrupted.store(true);
}

// The recording from --start on, to play.
std::vector<ImuSample> samples_to_play(const DemoArguments& a) {
  std::vector<ImuSample> samples;
  SampleLogReader reader(a.from);
  for (ImuSample s; reader.next(s);) {
    if (s.t_s >= a.start_s) samples.push_back(s);
  }
  if (samples.size() < 2) throw cli::UsageError("--start: " + a.from + " ends before that");
  return samples;
}

// One estimate as a line: time, the daemon's measured rate ("--" until its first whole second),
// roll, pitch, yaw, bias and status.
void print_estimate(const daemon::EstimateMessage& att, double rate_hz) {
  char rate[16];
  if (rate_hz > 0) {
    std::snprintf(rate, sizeof rate, "%6.1f", rate_hz);
  } else {
    std::snprintf(rate, sizeof rate, "    --");
  }
  const Eigen::Vector3d bias_deg_s = att.bias_rad_s * cli::kDegPerRad;
  std::printf(
      "t %7.2f s  %s Hz  roll %7.2f  pitch %7.2f  yaw %7.2f deg  bias %6.3f %6.3f "
      "%6.3f deg/s  status %s\n",
      att.time_s, rate, att.roll_deg, att.pitch_deg, att.yaw_deg, bias_deg_s.x(), bias_deg_s.y(),
      bias_deg_s.z(), status_names(att.status).c_str());
  std::fflush(stdout);
}

// A client of the daemon, as any program would be: watches at 4 Hz and asks for the device once
// a second (for its rate), until `seconds` (or ^C). Returns the exit status: 1 if no estimate came.
int watch_the_daemon(const std::string& address, double seconds, bool until_interrupted) {
  daemon::ProtocolClient client(address);
  client.send("?WATCH={\"enable\":true,\"rate\":4};\n");
  double rate_hz = 0.0, next_device_poll = 0.0;
  int shown = 0;
  const auto start = std::chrono::steady_clock::now();
  for (;;) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (g_interrupted.load() || (!until_interrupted && elapsed >= seconds)) break;
    if (elapsed >= next_device_poll) {
      client.send("?DEVICE;\n");
      next_device_poll = elapsed + 1.0;
    }
    const std::string line = client.line(0.2);
    if (line.empty()) continue;
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (const auto device = daemon::read_device_message(j)) {
      rate_hz = std::isnan(device->rate_hz) ? 0.0 : device->rate_hz;
    }
    if (const auto att = daemon::read_estimate_message(j)) {
      print_estimate(*att, rate_hz);
      ++shown;
    }
  }
  if (shown > 0) return 0;
  std::fprintf(stderr, "imutrack demo: no estimate arrived\n");
  return 1;
}

// Runs the command as its arguments say; the options above only fill them in: an emulated IMU on
// a pty, the daemon on it, and a client of the daemon printing what it gets.
int run_demo(DemoArguments& a) {
  spdlog::set_level(spdlog::level::warn);
  std::vector<ImuSample> samples = samples_to_play(a);
  const auto dir =
      std::filesystem::temp_directory_path() / ("imutrack-demo-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  EmulatorOptions emulator;
  emulator.protocol = a.protocol;
  emulator.link_path = (dir / "imu").string();
  emulator.loop = true;
  std::unique_ptr<EmulatedImu> imu;
  try {
    imu = std::make_unique<EmulatedImu>(emulator, std::move(samples));
  } catch (const std::invalid_argument& e) {
    throw cli::UsageError(e.what());
  }
  daemon::DaemonConfig config;
  config.device = emulator.link_path;
  config.protocol = a.protocol;
  config.listen = a.listen;
  const auto view = cli::start_web_view(a.web);  // outlives the daemon, which feeds it
  daemon::Daemon d(config);
  if (view) d.add_live_sink(*view.sink);
  // With the web view open the demo runs until Ctrl-C, unless --seconds says otherwise.
  const bool until_interrupted = view && a.seconds_option->count() == 0;
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);

  std::atomic<bool> stop{false};
  std::thread device([&] { imu->run(stop); });
  std::thread server([&] { d.run(); });
  std::printf("emulated %s IMU on %s (%s), playing %s\n", a.protocol.c_str(),
              imu->device_path().c_str(), emulator.link_path.c_str(), a.from.c_str());
  std::printf("daemon on %s; client: ?WATCH={\"enable\":true,\"rate\":4};\n",
              d.listen_address().c_str());
  if (view) {
    std::printf("web view on %s%s\n", view.where.c_str(),
                until_interrupted ? " (Ctrl-C ends the demo)" : "");
  }
  std::printf("\n");
  std::fflush(stdout);

  int status = 0;
  try {
    status = watch_the_daemon(d.listen_address(), a.seconds, until_interrupted);
  } catch (const IoError& e) {
    std::fprintf(stderr, "imutrack demo: %s\n", e.what());
    status = 1;
  }
  stop = true;
  d.stop();
  device.join();
  server.join();
  std::filesystem::remove_all(dir);
  return status;
}

}  // namespace

std::function<int()> add_demo_command(CLI::App& app) {
  auto a = std::make_shared<DemoArguments>();
  CLI::App* cmd = app.add_subcommand(
      "demo", "Emulated IMU on a pty, the daemon on it, and a live client, for a few seconds");
  cmd->add_option("--from", a->from, "Sample log the emulated IMU plays (default: x-io's sample)");
  cli::add_protocol_option(*cmd, a->protocol, "Protocol the emulated IMU speaks")
      ->default_val("mip");
  cmd->add_option("--start", a->start_s, "Play the recording from this time, seconds")
      ->default_val(12.5);
  a->seconds_option = cmd->add_option("--seconds", a->seconds,
                                      "How long to show the live line (with --http: until "
                                      "Ctrl-C unless given)")
                          ->check(cli::positive_number)
                          ->default_val(5.0);
  cmd->add_option("--listen", a->listen,
                  "Where the daemon listens, for other clients such as imutrack watch "
                  "(default: a free loopback port)");
  cli::add_web_options(*cmd, a->web, "127.0.0.1:2949");

  return [a] { return run_demo(*a); };
}

}  // namespace imutrack
