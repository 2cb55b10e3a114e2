#include "allan_command.hpp"

#include <unistd.h>

#include <cstdio>
#include <memory>
#include <optional>
#include <string_view>

#include "cli_values.hpp"
#include "imutrack/bags/log_samples.hpp"
#include "imutrack/calibration/allan_report.hpp"
#include "imutrack/logs/io_error.hpp"
#include "imutrack/logs/option_error.hpp"
#include "imutrack/logs/output_file.hpp"
#include "imutrack/logs/output_paths.hpp"
#include "terminal_progress.hpp"

namespace imutrack {

namespace {

struct AllanArguments {
  std::string log, csv, svg, kalibr;
  std::string window;              ///< "T0:T1", seconds; empty: the whole log
  std::string rostopic = "/imu0";  ///< Kalibr's topic of the IMU
  bool partial = false;  ///< write Kalibr's file even with figures the recording cannot give
  std::string columns;   ///< --columns: the log's layout; empty: by name
  bags::TopicSelection topics;
};

// Kalibr takes every one of its four figures as measured: one this recording cannot give refuses
// the run, unless --partial asks for the file with .nan in its place.
void refuse_or_warn_unfitted(const AllanArguments& a, const KalibrNoiseModel& model,
                             double longest_tau_s) {
  std::string missing;
  for (const std::string& key : model.unfitted) {
    const bool walk = key.find("random_walk") != std::string::npos;
    char why[256];
    std::snprintf(why, sizeof why,
                  "%s: no axis's Allan deviation %s within the %.3g s of cluster time this "
                  "recording allows (record longer; or the readings do not vary)",
                  key.c_str(), walk ? "rises at +1/2" : "falls at -1/2", longest_tau_s);
    if (a.partial)
      std::fprintf(stderr, "warning: %s: %s is .nan: %s\n", a.log.c_str(), key.c_str(), why);
    missing += (missing.empty() ? "" : "; ") + std::string(why);
  }
  if (!missing.empty() && !a.partial) {
    throw IoError::in_file(
        a.log, "--kalibr: " + missing + "; nothing written (--partial writes the file with .nan)");
  }
}

// Runs the command as its arguments say; the options above only fill them in.
int run_allan(AllanArguments& a) {
  refuse_output_over_input("--output", a.csv, {a.log});
  refuse_output_over_input("--svg", a.svg, {a.log});
  refuse_output_over_input("--kalibr", a.kalibr, {a.log});
  cli::TerminalProgress line("", 0);
  const auto progress = [&](std::string_view what) { line.say(what); };
  std::optional<TimeWindow> window;
  if (!a.window.empty()) window = cli::parse_time_window("--window", a.window);
  const std::optional<ColumnLayout> columns = cli::parse_columns_option(a.columns);
  const ColumnLayout* layout = columns ? &*columns : nullptr;
  std::unique_ptr<SampleSource> samples;
  try {
    samples = bags::open_log_samples(
        a.log, {layout, TimeColumnOrder::Rule::strictly_increasing, a.topics});
  } catch (const OptionError& e) {
    throw cli::UsageError(e.spelled(cli::topic_flag));
  }
  const RestLogAllan allan = allan_of_rest_samples(*samples, a.log, window, progress);
  line.finish();
  cli::say_columns(a.log, allan.columns_note);
  cli::warn(allan.cut_last_row);
  const double tau0 = allan.tau0_s;
  if (allan.longest_interval_s > 1.5 * tau0 || allan.shortest_interval_s < 0.5 * tau0) {
    std::fprintf(stderr,
                 "warning: %s: sample intervals range over %.3g..%.3g s around a median of %.3g "
                 "s; the Allan deviation assumes uniform sampling\n",
                 a.log.c_str(), allan.shortest_interval_s, allan.longest_interval_s, tau0);
  }
  const auto& axes = allan.axes;
  std::printf(
      "%zu samples at %.6g Hz (median interval %.6g s), %zu cluster times from %.3g to %.3g s\n",
      allan.samples, 1.0 / tau0, tau0, axes[0].curve.tau_s.size(), axes[0].curve.tau_s.front(),
      axes[0].curve.tau_s.back());
  std::printf(
      "axis  N (unit/sqrt(Hz))  B (unit)      at tau (s)  K (unit/s/sqrt(Hz))   "
      "[gyro: rad/s; accel: m/s^2]\n");
  for (const auto& x : axes) {
    std::printf("%-4s  %-17.4e  %-12.4e  %-10.3g  %.4e\n", x.name.c_str(),
                x.noise.angle_random_walk, x.noise.bias_instability, x.noise.tau_at_minimum_s,
                x.noise.rate_random_walk);
  }
  // The curve's lowest point at the longest cluster time is no minimum: it would go on falling
  // in a longer recording, so B there is an upper bound (IEEE 952, the flicker floor not reached).
  std::string bounds;
  for (const auto& x : axes) {
    if (!x.noise.constant && x.noise.tau_at_minimum_s >= x.curve.tau_s.back())
      bounds += (bounds.empty() ? "" : ", ") + x.name;
  }
  if (!bounds.empty()) {
    std::printf(
        "B of %s is an upper bound: the curve still falls at the longest cluster time (%.3g s); "
        "a longer rest finds its minimum\n",
        bounds.c_str(), axes[0].curve.tau_s.back());
  }
  for (const auto& x : axes) {
    if (x.noise.constant) {
      std::fprintf(stderr, "warning: %s: %s does not vary: no noise to measure on it\n",
                   a.log.c_str(), x.name.c_str());
    }
  }
  // Kalibr's file first: one that cannot be complete refuses the run before anything is written.
  std::optional<KalibrNoiseModel> model;
  if (!a.kalibr.empty()) {
    model = kalibr_imu_yaml(allan, a.log, a.rostopic);
    refuse_or_warn_unfitted(a, *model, axes[0].curve.tau_s.back());
  }
  if (!a.csv.empty()) write_file_replacing(a.csv, allan_curves_csv(allan));
  if (!a.svg.empty()) write_file_replacing(a.svg, allan_svg(axes, "Allan deviation of " + a.log));
  if (model) write_file_replacing(a.kalibr, model->yaml);
  return 0;
}

}  // namespace

std::function<int()> add_allan_command(CLI::App& app) {
  auto a = std::make_shared<AllanArguments>();
  CLI::App* cmd = app.add_subcommand(
      "allan", "Allan deviation of each gyro and accel axis, and the noise parameters N, B, K");
  cmd->add_option("LOG", a->log, "Sample log recorded at rest (plain or .gz)")->required();
  cmd->add_option("-o,--output", a->csv, "Write the curves as CSV: tau_s,gx,gy,gz[,ax,ay,az]");
  cli::add_columns_option(*cmd, a->columns, false);
  cli::add_topic_options(*cmd, a->topics);
  cmd->add_option("--svg", a->svg, "Write a log-log plot with the fitted slopes");
  cmd->add_option("--kalibr", a->kalibr, "Write Kalibr's imu.yaml noise fields");
  cmd->add_option("--rostopic", a->rostopic, "The IMU's topic in Kalibr's imu.yaml")
      ->default_val("/imu0");
  cmd->add_flag("--partial", a->partial,
                "--kalibr: write the file even when a figure cannot be measured from this "
                "recording (as .nan); without it such a run writes nothing and exits 1");
  cmd->add_option("--window", a->window,
                  "Use only the samples in T0:T1 s (the rest within a longer log)");

  return [a] { return run_allan(*a); };
}

}  // namespace imutrack
