#include "emulate_command.hpp"

#include <atomic>
#include <csignal>
#include <cstdio>
#include <memory>
#include <vector>

#include "cli_values.hpp"
#include "imutrack/drivers/serial/emulated_imu.hpp"
#include "imutrack/logs/sample_log_reader.hpp"
#include "number_validators.hpp"

namespace imutrack {

namespace {
std::atomic<bool> g_stop{false};
void request_stop(int) {
  g_stop.store(true);
}

struct EmulateArguments {
  EmulatorOptions emulator;
  std::string log;                 ///< sample log to play
  double disconnect_after_s = 0;   ///< 0: never unplug
  std::vector<double> clock_jump;  ///< AT,BY: the device's clock jumps by BY s at AT s
};

// Runs the command as its arguments say; the options above only fill them in.
int run_emulate(EmulateArguments& a) {
  if (a.disconnect_after_s > 0) a.emulator.disconnect_after_s = a.disconnect_after_s;
  if (a.clock_jump.size() == 2) {
    a.emulator.clock_jump_at_s = a.clock_jump[0];
    a.emulator.clock_jump_s = a.clock_jump[1];
  }
  std::string cut_row;
  std::vector<ImuSample> samples = read_sample_log(a.log, &cut_row);
  cli::warn(cut_row);
  if (samples.empty()) throw cli::UsageError("--from: " + a.log + " has no samples");
  std::unique_ptr<EmulatedImu> imu;
  try {
    imu = std::make_unique<EmulatedImu>(a.emulator, std::move(samples));
  } catch (const std::invalid_argument& e) {
    throw cli::UsageError(e.what());
  }
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);
  // The device path on stdout, alone on its line, for scripts: DEV=$(imutrack emulate ... | head
  // -1)
  std::printf("%s\n", imu->device_path().c_str());
  std::fflush(stdout);
  const EmulatorCounters c = imu->run(g_stop);
  std::fprintf(stderr,
               "emulated %llu samples, %llu bytes sent, %llu corrupted, %llu dropped, %llu "
               "unread, %llu disconnects; writes up to %.1f ms late (the host woke it late)\n",
               static_cast<unsigned long long>(c.samples_sent),
               static_cast<unsigned long long>(c.bytes_sent),
               static_cast<unsigned long long>(c.bytes_corrupted),
               static_cast<unsigned long long>(c.bytes_dropped),
               static_cast<unsigned long long>(c.bytes_unread),
               static_cast<unsigned long long>(c.disconnects), c.most_late_s * 1e3);
  return 0;
}

}  // namespace

std::function<int()> add_emulate_command(CLI::App& app) {
  auto a = std::make_shared<EmulateArguments>();
  EmulatorOptions* o = &a->emulator;
  std::string* log = &a->log;
  double* disconnect = &a->disconnect_after_s;
  CLI::App* cmd = app.add_subcommand(
      "emulate", "Emulate a serial IMU on a pseudo-terminal, playing a sample log in real time");
  cli::add_protocol_option(*cmd, o->protocol, "Protocol to speak")->required();
  cmd->add_option("--from", *log, "Sample log to play (plain or .gz)")->required();
  cmd->add_option("--columns", o->protocol_options.ascii_columns,
                  "ascii line layout (default: motioncal)");
  cmd->add_flag("--vectornav-ascii", o->protocol_options.vectornav_ascii,
                "vectornav: send ASCII $VNIMU records (no device time) instead of binary output");
  cmd->add_option("--link", o->link_path,
                  "Keep a symbolic link here to the current pty (it changes on each replug)");
  cmd->add_option("--speed", o->speed, "Playback speed, times real time")
      ->check(cli::positive_number)
      ->default_val(1.0);
  cmd->add_flag("--loop", o->loop, "Start over at the end of the log");
  cmd->add_option("--corrupt", o->corrupt_rate, "Probability that a byte is flipped")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--drop", o->drop_rate, "Probability that a byte is dropped")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--disconnect-after", *disconnect,
                  "Unplug after this many seconds (the pty closes), then replug")
      ->check(cli::positive_number);
  cmd->add_option("--reconnect-after", o->reconnect_after_s, "Seconds unplugged (default 1)")
      ->check(cli::non_negative_number);
  cmd->add_option("--clock-jump", a->clock_jump,
                  "AT,BY: the device's clock jumps by BY seconds at AT seconds into the stream "
                  "(a reset to 0: BY = -AT); the samples still come when due")
      ->expected(2)
      ->delimiter(',');
  cmd->add_option("--seed", o->seed, "Seed of the fault injection and the jitter");
  cmd->add_option("--crystal-ppm", o->crystal_ppm,
                  "The sensor's clock runs this many parts per million fast (default 0)");
  cmd->add_option("--crystal-drift-ppm", o->crystal_drift_ppm,
                  "... and drifts by this much either way over 4 minutes (default 0)")
      ->check(cli::non_negative_number);
  cmd->add_option("--adapter-latency", o->adapter_latency_s,
                  "Deliver through a USB-serial adapter with this latency timer, s (FTDI: 0.016): "
                  "bytes come in 62-byte packets or when the timer runs out (default 0: none)")
      ->check(cli::non_negative_number);
  cmd->add_option("--baud,--adapter-baud", o->baud,
                  "The sensor's UART rate: a frame's bytes leave one by one at it, into the "
                  "adapter if there is one, else the frame is written when its last byte has left "
                  "(default 0: a frame at once, as a USB CDC device sends it)")
      ->check(cli::non_negative_number);
  cmd->add_option("--jitter", o->jitter_s, "Each packet leaves up to this much later, s")
      ->check(cli::non_negative_number);

  return [a] { return run_emulate(*a); };
}

}  // namespace imutrack
