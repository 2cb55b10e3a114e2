#include "calibrate_command.hpp"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <utility>

#include "calibrate_mag_command.hpp"
#include "calibrate_multipos_command.hpp"
#include "cli_values.hpp"
#include "imutrack/calibration/calibration_file.hpp"
#include "imutrack/calibration/gyro_bias_fit.hpp"
#include "imutrack/calibration/median.hpp"
#include "imutrack/calibration/rest_check.hpp"
#include "imutrack/calibration/static_intervals.hpp"
#include "imutrack/logs/io_error.hpp"
#include "imutrack/logs/output_paths.hpp"
#include "imutrack/logs/sample_log_reader.hpp"
#include "imutrack/logs/utc_time.hpp"
#include "imutrack/tracker/plausible_reading.hpp"
#include "imutrack/tracker/tracker_params.hpp"
#include "shown_units.hpp"

namespace imutrack {

namespace {

struct BiasArguments {
  std::string log, output, window, columns;
  bags::TopicSelection topics;
  bool force = false;  ///< write the fit even where the samples were not a rest
};

// Each stretch of the rest must be one (rest_check.hpp): a steady turn fits as a bias.
void check_rests(const BiasArguments& a, const std::vector<std::vector<ImuSample>>& stretches) {
  for (const auto& stretch : stretches) {
    const std::string why = why_not_at_rest(stretch);
    if (why.empty()) continue;
    char span[64];
    std::snprintf(span, sizeof span, "%.3f..%.3f s", stretch.front().t_s, stretch.back().t_s);
    if (a.force) {
      std::fprintf(stderr, "warning: %s: not at rest in %s: %s (written: --force)\n", a.log.c_str(),
                   span, why.c_str());
      continue;
    }
    throw IoError::in_file(a.log, std::string("not at rest in ") + span + ": " + why +
                                      "; nothing written (--force writes the fit all the same)");
  }
}

// The samples whose rate is finite and within what an IMU can report: one corrupted value would
// otherwise become the bias (1e200 rad/s gave 3e304) or make it NaN.
std::vector<ImuSample> plausible_samples(std::vector<ImuSample> samples, const std::string& log) {
  const double bound = TrackerParams{}.max_rate_rad_s;
  const auto bad = std::remove_if(samples.begin(), samples.end(), [&](const ImuSample& s) {
    return !within_range(s.gyro_rad_s, bound);  // the reader refuses a time that is not finite
  });
  if (const auto n = samples.end() - bad; n > 0) {
    std::fprintf(stderr,
                 "warning: %s: %td samples skipped (a rate not finite or beyond %g rad/s)\n",
                 log.c_str(), n, bound);
  }
  samples.erase(bad, samples.end());
  return samples;
}

int calibrate_bias(const BiasArguments& a) {
  refuse_output_over_input("--output", a.output, {a.log});
  const std::vector<ImuSample> all =
      plausible_samples(cli::read_log_with_columns(a.log, a.columns, a.topics).samples, a.log);
  if (all.size() < 20) throw cli::UsageError(a.log + ": too few samples to calibrate");
  std::vector<std::vector<ImuSample>> stretches;
  std::string where;
  if (!a.window.empty()) {
    const TimeWindow w = cli::parse_time_window("--window", a.window);
    stretches.emplace_back();
    for (const auto& s : all) {
      if (w.contains(s.t_s)) stretches.back().push_back(s);
    }
    where = "in " + a.window + " s";
  } else {
    // The static intervals, with thresholds learned from the log's first 2 s (which must be still).
    const auto intervals = detect_static_intervals(all);
    for (const auto& iv : intervals) {
      stretches.emplace_back(all.begin() + static_cast<std::ptrdiff_t>(iv.begin),
                             all.begin() + static_cast<std::ptrdiff_t>(iv.end));
    }
    where = "in " + std::to_string(intervals.size()) + " static intervals";
  }
  std::vector<ImuSample> rest;
  for (const auto& stretch : stretches) rest.insert(rest.end(), stretch.begin(), stretch.end());
  if (rest.size() < 20) {
    throw cli::UsageError(a.log + ": no rest found " + where +
                          ": record at least 10 s without moving, or give --window T0:T1");
  }
  check_rests(a, stretches);
  const GyroBiasFit fit = fit_gyro_bias(rest, median_interval_s(all));
  if (!fit.bias_rad_s.allFinite() || !fit.noise_density_rad_s_sqrt_hz.allFinite()) {
    throw cli::UsageError(a.log + ": the bias fit gave no finite result; nothing written");
  }
  // A fit's bias to 4 decimals of °/s: its standard error is about 0.001 °/s.
  const Eigen::Vector3d b = fit.bias_rad_s * cli::kDegPerRad,
                        e = fit.standard_error_rad_s * cli::kDegPerRad;
  std::printf("gyro bias: %.4f, %.4f, %.4f deg/s (standard error %.4f, %.4f, %.4f)\n", b.x(), b.y(),
              b.z(), e.x(), e.y(), e.z());
  std::printf("noise: %.3e, %.3e, %.3e rad/s per sample; density %.3e, %.3e, %.3e rad/s/sqrt(Hz)\n",
              fit.noise_stddev_rad_s.x(), fit.noise_stddev_rad_s.y(), fit.noise_stddev_rad_s.z(),
              fit.noise_density_rad_s_sqrt_hz.x(), fit.noise_density_rad_s_sqrt_hz.y(),
              fit.noise_density_rad_s_sqrt_hz.z());
  std::printf("used %zu samples %s (%zu windows of 0.1 s, %zu down-weighted by the robust loss)\n",
              fit.samples, where.c_str(), fit.windows, fit.windows_downweighted);
  for (const auto& w : fit.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  if (!a.output.empty()) {
    Calibration c;
    c.gyro = SensorCalibration{fit.bias_rad_s, Eigen::Matrix3d::Identity()};
    // The worst axis, as `imutrack allan --kalibr` reports it.
    c.noise["gyro_noise_density"] = fit.noise_density_rad_s_sqrt_hz.maxCoeff();
    write_calibration_output(a.output, std::move(c), a.log, "bias");
  }
  return 0;
}

}  // namespace

void write_calibration_output(const std::string& path, Calibration file, const std::string& input,
                              const char* method) {
  file.source_input = input;
  file.source_time = utc_now_iso8601();
  file.source_method = method;
  write_calibration_file(path, file);
}

std::function<int()> add_calibrate_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("calibrate", "Fit calibrations from recorded logs");
  cmd->require_subcommand(1);
  auto bias = std::make_shared<BiasArguments>();
  CLI::App* b = cmd->add_subcommand(
      "bias", "Gyro bias from the log's rest (robust Ceres fit), with its standard error");
  b->add_option("LOG", bias->log, "Sample log with the sensor at rest (plain or .gz)")->required();
  b->add_option("--window", bias->window,
                "Use the samples in T0:T1 s (default: the static intervals found)");
  b->add_option("-o,--output", bias->output, "Write the calibration file (JSON)");
  cli::add_columns_option(*b, bias->columns, false);
  cli::add_topic_options(*b, bias->topics);
  b->add_flag("--force", bias->force,
              "Write the fit even when the samples do not look like a rest (a gyro whose "
              "zero-rate offset is beyond 5 deg/s, with no magnetometer to tell it from a turn)");
  auto multipos = add_calibrate_multipos_command(*cmd);
  // (Not a structured binding: clang 14 cannot capture one.)
  const auto mag = add_calibrate_mag_command(*cmd);
  return [bias, b, multipos, mag]() {
    if (b->parsed()) return calibrate_bias(*bias);
    return mag.first->parsed() ? mag.second() : multipos();
  };
}

}  // namespace imutrack
