#include "calibrate_mag_command.hpp"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <utility>

#include "calibrate_command.hpp"
#include "cli_values.hpp"
#include "imutrack/calibration/calibration_file.hpp"
#include "imutrack/calibration/fit_refused.hpp"
#include "imutrack/calibration/mag_fit.hpp"
#include "imutrack/logs/io_error.hpp"
#include "imutrack/logs/output_paths.hpp"
#include "imutrack/logs/sample_log_reader.hpp"
#include "imutrack/tracker/plausible_reading.hpp"
#include "imutrack/tracker/tracker_params.hpp"

namespace imutrack {

namespace {

struct MagArguments {
  std::string log, output, window, columns;
  bags::TopicSelection topics;
  bool force = false;  ///< write a fit that did not converge
};

// The log's field readings in the window, each finite and within any magnetometer's range (the
// others, corrupted readings, are counted in a warning).
std::vector<Eigen::Vector3d> field_readings(const MagArguments& a) {
  const std::vector<ImuSample> samples =
      cli::read_log_with_columns(a.log, a.columns, a.topics).samples;
  std::optional<TimeWindow> window;
  if (!a.window.empty()) window = cli::parse_time_window("--window", a.window);
  std::vector<Eigen::Vector3d> readings;
  std::size_t skipped = 0;
  const double bound = TrackerParams{}.max_field_uT;
  for (const ImuSample& s : samples) {
    if (!s.mag_uT || (window && !window->contains(s.t_s))) continue;
    if (!within_range(*s.mag_uT, bound)) {
      ++skipped;
      continue;
    }
    readings.push_back(*s.mag_uT);
  }
  if (skipped > 0) {
    std::fprintf(stderr, "warning: %s: %zu readings skipped (not finite or beyond %g)\n",
                 a.log.c_str(), skipped, bound);
  }
  return readings;
}

void print_mag_fit(const MagFit& fit) {
  std::printf("hard iron (bias): %.4f, %.4f, %.4f (raw units)\n", fit.bias.x(), fit.bias.y(),
              fit.bias.z());
  if (fit.shape == MagFitShape::sphere) {
    std::printf("soft iron: not fitted (the identity), the directions too few for it\n");
  } else {
    std::printf("soft iron (symmetric matrix):\n");
    for (int r = 0; r < 3; ++r) {
      std::printf("  [%10.6f %10.6f %10.6f]\n", fit.matrix(r, 0), fit.matrix(r, 1),
                  fit.matrix(r, 2));
    }
  }
  std::printf(
      "field norm %.4f; spread of the norm %.2f%% before, %.2f%% after; residual RMS %.4f\n",
      fit.field_norm, 100 * fit.raw_norm_spread, 100 * fit.fitted_norm_spread, fit.residual_rms);
  std::printf("%zu readings; coverage of directions %.3f (0.333: all round)\n", fit.readings,
              fit.coverage);
  std::fflush(stdout);  // the figures before what they warn of, on a terminal and in a pipe
}

// One calibration file collects what each method fits: an existing one keeps its other sections,
// and its mag section is replaced.
void write_mag_section(const MagFit& fit, const MagArguments& a) {
  Calibration file;
  std::error_code ec;
  if (std::filesystem::exists(a.output, ec)) {
    file = read_calibration_file(a.output);
    if (file.gyro || file.accel) {
      std::printf("kept the %s section%s of %s\n",
                  file.gyro && file.accel ? "gyro and accel"
                  : file.gyro             ? "gyro"
                                          : "accel",
                  file.gyro && file.accel ? "s" : "", a.output.c_str());
    }
  }
  file.mag = SensorCalibration{fit.bias, fit.matrix};
  write_calibration_output(a.output, std::move(file), a.log, "mag");
}

int calibrate_mag(const MagArguments& a) {
  refuse_output_over_input("--output", a.output, {a.log});
  const std::vector<Eigen::Vector3d> readings = field_readings(a);
  MagFit fit;
  try {
    fit = fit_mag_calibration(readings);
  } catch (const std::invalid_argument& e) {
    throw cli::UsageError(a.log + ": " + e.what());
  } catch (const FitRefused& e) {
    throw IoError::in_file(a.log, std::string(e.what()) + "; nothing written");
  }
  if (!fit.bias.allFinite() || !fit.matrix.allFinite()) {
    throw IoError::in_file(a.log, "the magnetometer fit gave no finite result; nothing written");
  }
  print_mag_fit(fit);
  for (const auto& w : fit.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  if (const auto why = why_not_applicable(fit); why && !a.force) {
    throw IoError::in_file(
        a.log, "magnetometer: " + *why + "; nothing written (--force writes it all the same)");
  }
  if (!a.output.empty()) write_mag_section(fit, a);
  return 0;
}

}  // namespace

std::pair<CLI::App*, std::function<int()>> add_calibrate_mag_command(CLI::App& calibrate) {
  auto a = std::make_shared<MagArguments>();
  CLI::App* cmd = calibrate.add_subcommand(
      "mag", "Magnetometer hard and soft iron from a log of turns in every direction (Ceres)");
  cmd->add_option("LOG", a->log, "Sample log with mx,my,mz, the sensor turned all round")
      ->required();
  cmd->add_option("--window", a->window, "Use the readings in T0:T1 s (default: all)");
  cli::add_columns_option(*cmd, a->columns, false);
  cli::add_topic_options(*cmd, a->topics);
  cmd->add_option("-o,--output", a->output,
                  "Write the mag section into this calibration file (its other sections kept)");
  cmd->add_flag("--force", a->force, "Write the fit even if the solver did not converge");
  return {cmd, [a]() { return calibrate_mag(*a); }};
}

}  // namespace imutrack
