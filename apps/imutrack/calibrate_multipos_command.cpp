#include "calibrate_multipos_command.hpp"

#include <cstdio>
#include <memory>
#include <utility>

#include "calibrate_command.hpp"
#include "cli_values.hpp"
#include "imutrack/calibration/calibration_file.hpp"
#include "imutrack/calibration/multi_position_calibration.hpp"
#include "imutrack/logs/io_error.hpp"
#include "imutrack/logs/output_paths.hpp"
#include "imutrack/logs/sample_log_reader.hpp"
#include "number_validators.hpp"
#include "terminal_progress.hpp"

namespace imutrack {

namespace {

struct MultiposArguments {
  std::string log, output, columns;
  bags::TopicSelection topics;
  MultiPositionParams params;
  double gyro_scale = 0;  ///< 0: searched
  bool verbose = false;
};

void print_matrix(const char* name, const Eigen::Matrix3d& m) {
  for (int r = 0; r < 3; ++r) {
    std::printf("  %-12s [%13.6e %13.6e %13.6e]\n", r == 0 ? name : "", m(r, 0), m(r, 1), m(r, 2));
  }
}

// M = T K with unit-diagonal T: K = diag(M), T = M K⁻¹ (Tedaldi et al., eq. 3 and 6).
void print_scale_and_misalignment(const Eigen::Matrix3d& m, const char* unit) {
  const Eigen::Vector3d k = m.diagonal();
  const Eigen::Matrix3d t = m * k.cwiseInverse().asDiagonal();
  std::printf("  scale        %.6e, %.6e, %.6e %s\n", k.x(), k.y(), k.z(), unit);
  std::printf(
      "  misalignment (off-diagonal of T, mrad) yz %.3f zy %.3f zx %.3f xz %.3f xy %.3f "
      "yx %.3f\n",
      -t(0, 1) * 1e3, t(0, 2) * 1e3, -t(1, 2) * 1e3, t(1, 0) * 1e3, -t(2, 0) * 1e3, t(2, 1) * 1e3);
}

// The per-pose table, CSV.
void print_poses(const MultiPositionCalibration& c) {
  std::printf("pose,t_begin_s,t_end_s,norm_error_m_s2,turn_residual_deg\n");
  for (std::size_t i = 0; i < c.intervals.size(); ++i) {
    std::printf("%zu,%.3f,%.3f,%.6f,", i, c.intervals[i].begin_s, c.intervals[i].end_s,
                c.accel.norm_error_m_s2[i]);
    if (i < c.gyro.residual_deg.size()) {
      std::printf("%.4f\n", c.gyro.residual_deg[i]);
    } else {
      std::printf("\n");
    }
  }
}

// What the fit found, on standard output (the per-pose table with --verbose).
void print_multipos(const MultiPositionCalibration& c, const MultiposArguments& a) {
  const double g = a.params.gravity_m_s2;
  const char* raw_unit = a.params.raw_counts ? "counts" : "SI";
  double static_s = 0;
  for (const auto& iv : c.intervals) static_s += iv.end_s - iv.begin_s;
  std::printf("static poses: %zu (%.1f s in all)\n", c.intervals.size(), static_s);
  const auto& am = c.accel.model;
  std::printf("accelerometer (corrected = T K (raw - b)), %d iterations%s\n", c.accel.iterations,
              c.accel.converged ? "" : ", NOT CONVERGED");
  std::printf("  bias         %.6f, %.6f, %.6f %s\n", am.bias.x(), am.bias.y(), am.bias.z(),
              raw_unit);
  print_scale_and_misalignment(am.matrix(), "m/s^2 per raw unit");
  std::printf("  |a| - g at the poses: RMS %.2e m/s^2, max %.4f%% of g = %.5f m/s^2\n",
              c.accel.rms_norm_error_m_s2, c.max_norm_error_fraction * 100,
              c.max_norm_error_fraction * g);
  const Eigen::Vector3d& gb = c.gyro_bias.bias_rad_s;
  std::printf("gyro (omega = M (raw - b)), %d iterations%s\n", c.gyro.iterations,
              c.gyro.converged ? "" : ", NOT CONVERGED");
  std::printf("  bias         %.6f, %.6f, %.6f %s (from %zu static samples)\n", gb.x(), gb.y(),
              gb.z(), raw_unit, c.gyro_bias.samples);
  if (a.params.raw_counts) {
    std::printf("  scale guess  %.6e rad/s per count (%s)\n", c.gyro_scale_guess,
                a.params.gyro_scale_guess ? "given" : "searched");
  }
  print_matrix("M", c.gyro.matrix);
  print_scale_and_misalignment(c.gyro.matrix, "rad/s per raw unit");
  std::printf("  gravity direction after each turn: RMS %.3f deg, max %.3f deg over %zu turns\n",
              c.gyro.rms_residual_deg,
              c.gyro.residual_deg.empty()
                  ? 0.0
                  : *std::max_element(c.gyro.residual_deg.begin(), c.gyro.residual_deg.end()),
              c.gyro.residual_deg.size());
  if (a.verbose) print_poses(c);
}

// The calibration file: both sensors' models, and the gyro's noise density.
void write_multipos(const MultiPositionCalibration& c, const MultiposArguments& a) {
  Calibration file;
  file.accel = SensorCalibration{c.accel.model.bias, c.accel.model.matrix()};
  file.gyro = SensorCalibration{c.gyro_bias.bias_rad_s, c.gyro.matrix};
  // Each corrected axis's density (the matrix mixes the raw axes' noise), the worst of them,
  // as `imutrack allan --kalibr` reports it.
  file.noise["gyro_noise_density"] =
      (c.gyro.matrix * c.gyro_bias.noise_density_rad_s_sqrt_hz.asDiagonal())
          .rowwise()
          .norm()
          .maxCoeff();
  write_calibration_output(a.output, std::move(file), a.log, "multipos");
}

int calibrate_multipos(MultiposArguments& a) {
  refuse_output_over_input("--output", a.output, {a.log});
  if (a.gyro_scale > 0) a.params.gyro_scale_guess = a.gyro_scale;
  cli::TerminalProgress progress("", 0);
  progress.say("reading " + a.log);
  const std::vector<ImuSample> samples =
      cli::read_log_with_columns(a.log, a.columns, a.topics).samples;
  MultiPositionCalibration c;
  try {
    c = calibrate_multi_position(samples, a.params,
                                 [&](std::string_view stage) { progress.say(stage); });
  } catch (const CalibrationDataError& e) {
    throw IoError::in_file(a.log, e.what());
  }
  progress.finish();
  print_multipos(c, a);
  for (const auto& w : c.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  if (!a.output.empty()) write_multipos(c, a);
  return 0;
}

}  // namespace

std::function<int()> add_calibrate_multipos_command(CLI::App& calibrate) {
  auto a = std::make_shared<MultiposArguments>();
  CLI::App* cmd = calibrate.add_subcommand(
      "multipos",
      "Accel and gyro bias, scale and misalignment from static poses (Tedaldi et al. 2014)");
  cmd->add_option("LOG", a->log, "Sample log: a rest, then 12+ static poses turned by hand")
      ->required();
  cmd->add_option("--gravity", a->params.gravity_m_s2, "Local gravity, m/s^2")
      ->check(CLI::Range(9.7, 9.9))
      ->default_val(a->params.gravity_m_s2);
  cmd->add_flag("--raw", a->params.raw_counts,
                "The log is in raw counts: fit the scales from counts (the gyro's is searched "
                "unless --gyro-scale)");
  cmd->add_option("--gyro-scale", a->gyro_scale,
                  "Initial gyro scale guess with --raw, rad/s per count")
      ->check(cli::positive_number);
  cmd->add_option("--initial-rest", a->params.static_detection.initial_rest_s,
                  "The rest the log starts with, s (sets the static thresholds)")
      ->check(cli::positive_number)
      ->default_val(a->params.static_detection.initial_rest_s);
  cmd->add_option("--min-static", a->params.static_detection.min_duration_s,
                  "Shortest static pose, s")
      ->check(cli::positive_number)
      ->default_val(a->params.static_detection.min_duration_s);
  cmd->add_flag("-v,--verbose", a->verbose, "Print each pose's residuals (CSV)");
  cmd->add_option("-o,--output", a->output, "Write the calibration file (JSON)");
  cli::add_columns_option(*cmd, a->columns, false);
  cli::add_topic_options(*cmd, a->topics);
  return [a]() { return calibrate_multipos(*a); };
}

}  // namespace imutrack
