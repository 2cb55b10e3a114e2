#include "allan_command.hpp"

#include <unistd.h>

#include <cstdio>
#include <memory>
#include <optional>
#include <string_view>

#include "cli_values.hpp"
#include "imutrack/calibration/allan_report.hpp"
#include "imutrack/logs/output_file.hpp"
#include "imutrack/logs/output_paths.hpp"

namespace imutrack {

namespace {

struct AllanArguments {
  std::string log, csv, svg, kalibr;
  std::string window;              ///< "T0:T1", seconds; empty: the whole log
  std::string rostopic = "/imu0";  ///< Kalibr's topic of the IMU
  std::string columns;             ///< --columns: the log's layout; empty: by name
};

// Runs the command as its arguments say; the options above only fill them in.
int run_allan(AllanArguments& a) {
  refuse_output_over_input("--output", a.csv, {a.log});
  refuse_output_over_input("--svg", a.svg, {a.log});
  refuse_output_over_input("--kalibr", a.kalibr, {a.log});
  bool progress_shown = false;
  const auto progress = [&](std::string_view what) {
    std::fprintf(stderr, "\r%.*s", static_cast<int>(what.size()), what.data());
    progress_shown = true;
  };
  std::optional<TimeWindow> window;
  if (!a.window.empty()) window = cli::parse_time_window("--window", a.window);
  const std::optional<ColumnLayout> columns = cli::parse_columns_option(a.columns);
  const ColumnLayout* layout = columns ? &*columns : nullptr;
  const RestLogAllan allan = ::isatty(STDERR_FILENO)
                                 ? allan_of_rest_log(a.log, window, progress, layout)
                                 : allan_of_rest_log(a.log, window, {}, layout);
  if (progress_shown) std::fprintf(stderr, "\n");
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
  if (!a.csv.empty()) write_file_replacing(a.csv, allan_curves_csv(allan));
  if (!a.svg.empty()) write_file_replacing(a.svg, allan_svg(axes, "Allan deviation of " + a.log));
  if (!a.kalibr.empty()) {
    const KalibrNoiseModel model = kalibr_imu_yaml(allan, a.log, a.rostopic);
    for (const std::string& key : model.unfitted) {
      std::fprintf(stderr,
                   "warning: %s: %s is .nan: no axis's Allan deviation %s within the %.3g s of "
                   "cluster time this recording allows (record longer)\n",
                   a.log.c_str(), key.c_str(),
                   key.find("random_walk") != std::string::npos ? "rises at +1/2" : "falls at -1/2",
                   axes[0].curve.tau_s.back());
    }
    write_file_replacing(a.kalibr, model.yaml);
  }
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
  cmd->add_option("--svg", a->svg, "Write a log-log plot with the fitted slopes");
  cmd->add_option("--kalibr", a->kalibr, "Write Kalibr's imu.yaml noise fields");
  cmd->add_option("--rostopic", a->rostopic, "The IMU's topic in Kalibr's imu.yaml")
      ->default_val("/imu0");
  cmd->add_option("--window", a->window,
                  "Use only the samples in T0:T1 s (the rest within a longer log)");

  return [a] { return run_allan(*a); };
}

}  // namespace imutrack
