#include "allan_command.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "cli_values.hpp"
#include "imutrack/calibration/allan_deviation.hpp"
#include "imutrack/calibration/median.hpp"
#include "imutrack/logs/io_error.hpp"
#include "imutrack/logs/output_file.hpp"
#include "imutrack/logs/output_paths.hpp"
#include "imutrack/logs/sample_log_reader.hpp"
#include "imutrack/tracker/plausible_reading.hpp"
#include "imutrack/tracker/tracker_params.hpp"

namespace imutrack {

namespace {

struct AllanArguments {
  std::string log, csv, svg, kalibr;
};

struct Axis {
  std::string name;  // gx .. az
  AllanCurve curve;
  NoiseParameters noise;
};

// A log-log plot: one polyline per axis, the fitted ±½ slopes dashed in the same colour.
std::string svg_plot(const std::vector<Axis>& axes, const std::string& title) {
  const char* colours[] = {"#d62728", "#2ca02c", "#1f77b4", "#ff7f0e", "#9467bd", "#8c564b"};
  double tmin = 1e300, tmax = 0, amin = 1e300, amax = 0;
  for (const auto& a : axes) {
    for (std::size_t i = 0; i < a.curve.tau_s.size(); ++i) {
      tmin = std::min(tmin, a.curve.tau_s[i]), tmax = std::max(tmax, a.curve.tau_s[i]);
      if (a.curve.adev[i] > 0)
        amin = std::min(amin, a.curve.adev[i]), amax = std::max(amax, a.curve.adev[i]);
    }
  }
  const double lx0 = std::floor(std::log10(tmin)), lx1 = std::ceil(std::log10(tmax));
  const double ly0 = std::floor(std::log10(amin)), ly1 = std::ceil(std::log10(amax));
  constexpr double W = 820, H = 520, L = 90, R = 170, T = 40, B = 60;
  const auto px = [&](double tau) {
    return L + (std::log10(tau) - lx0) / (lx1 - lx0) * (W - L - R);
  };
  const auto py = [&](double v) {
    return H - B - (std::log10(v) - ly0) / (ly1 - ly0) * (H - T - B);
  };
  char buf[256];
  std::string s =
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"820\" height=\"520\" "
      "font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" "
      "height=\"100%\" fill=\"white\"/>\n";
  std::snprintf(buf, sizeof buf, "<text x=\"%g\" y=\"24\" font-size=\"15\">%s</text>\n", L,
                title.c_str());
  s += buf;
  for (double d = lx0; d <= lx1; ++d) {
    std::snprintf(buf, sizeof buf,
                  "<line x1=\"%.1f\" y1=\"%g\" x2=\"%.1f\" y2=\"%g\" stroke=\"#ddd\"/><text "
                  "x=\"%.1f\" y=\"%g\" text-anchor=\"middle\">1e%g</text>\n",
                  px(std::pow(10, d)), T, px(std::pow(10, d)), H - B, px(std::pow(10, d)),
                  H - B + 18, d);
    s += buf;
  }
  for (double d = ly0; d <= ly1; ++d) {
    std::snprintf(buf, sizeof buf,
                  "<line x1=\"%g\" y1=\"%.1f\" x2=\"%g\" y2=\"%.1f\" stroke=\"#ddd\"/><text "
                  "x=\"%g\" y=\"%.1f\" text-anchor=\"end\">1e%g</text>\n",
                  L, py(std::pow(10, d)), W - R, py(std::pow(10, d)), L - 6,
                  py(std::pow(10, d)) + 4, d);
    s += buf;
  }
  std::snprintf(buf, sizeof buf,
                "<text x=\"%g\" y=\"%g\" text-anchor=\"middle\">τ (s)</text><text x=\"20\" "
                "y=\"%g\" transform=\"rotate(-90 20 %g)\" text-anchor=\"middle\">Allan deviation "
                "(rad/s; m/s²)</text>\n",
                (L + W - R) / 2, H - 16, (T + H - B) / 2, (T + H - B) / 2);
  s += buf;
  for (std::size_t k = 0; k < axes.size(); ++k) {
    const auto& a = axes[k];
    s += std::string("<polyline fill=\"none\" stroke=\"") + colours[k % 6] + "\" points=\"";
    for (std::size_t i = 0; i < a.curve.tau_s.size(); ++i) {
      if (a.curve.adev[i] <= 0) continue;
      std::snprintf(buf, sizeof buf, "%.1f,%.1f ", px(a.curve.tau_s[i]), py(a.curve.adev[i]));
      s += buf;
    }
    s += "\"/>\n";
    const auto dashed = [&](double a0, double exponent, double scale) {
      // σ = scale · τ^exponent across the plot
      const double t0 = std::pow(10, lx0), t1 = std::pow(10, lx1);
      std::snprintf(buf, sizeof buf,
                    "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" "
                    "stroke-dasharray=\"5,4\" opacity=\"0.6\"/>\n",
                    px(t0), py(scale * std::pow(t0, exponent)), px(t1),
                    py(scale * std::pow(t1, exponent)), colours[k % 6]);
      (void)a0;
      s += buf;
    };
    if (std::isfinite(a.noise.angle_random_walk)) dashed(0, -0.5, a.noise.angle_random_walk);
    if (std::isfinite(a.noise.rate_random_walk))
      dashed(0, 0.5, a.noise.rate_random_walk / std::sqrt(3.0));
    std::snprintf(
        buf, sizeof buf,
        "<line x1=\"%g\" y1=\"%zu\" x2=\"%g\" y2=\"%zu\" stroke=\"%s\" stroke-width=\"2\"/>"
        "<text x=\"%g\" y=\"%zu\">%s</text>\n",
        W - R + 15, 64 + 20 * k, W - R + 40, 64 + 20 * k, colours[k % 6], W - R + 46, 68 + 20 * k,
        a.name.c_str());
    s += buf;
  }
  std::snprintf(
      buf, sizeof buf,
      "<text x=\"%g\" y=\"%g\" fill=\"#555\">dashed: fitted slopes −½ (N) and +½ (K)</text>\n",
      W - R + 10, 64 + 20.0 * static_cast<double>(axes.size()) + 10);
  s += buf;
  return s + "</svg>\n";
}

// Runs the command as its arguments say; the options above only fill them in.
int run_allan(AllanArguments& a) {
  refuse_output_over_input("--output", a.csv, {a.log});
  refuse_output_over_input("--svg", a.svg, {a.log});
  refuse_output_over_input("--kalibr", a.kalibr, {a.log});
  const bool progress = ::isatty(STDERR_FILENO);
  SampleLogReader reader(a.log);
  std::vector<std::vector<double>> data(reader.has_accel() ? 6 : 3);
  std::vector<double> dt;
  double previous_t = 0;
  ImuSample s;
  const TrackerParams bounds;
  while (reader.next(s)) {
    // The deviation needs every sample of the rest: a corrupted one is refused, not skipped.
    // (The reader has already refused a time that is not finite.)
    if (!within_range(s.gyro_rad_s, bounds.max_rate_rad_s) ||
        (data.size() == 6 && !within_range(*s.accel_m_s2, bounds.max_specific_force_m_s2))) {
      char what[160];
      std::snprintf(what, sizeof what,
                    ": sample %zu (t = %g s): a reading not finite or beyond what an IMU "
                    "reports (%g rad/s, %g m/s^2)",
                    data[0].size() + 1, s.t_s, bounds.max_rate_rad_s,
                    bounds.max_specific_force_m_s2);
      throw cli::UsageError(a.log + what);
    }
    for (int i = 0; i < 3; ++i) data[i].push_back(s.gyro_rad_s[i]);
    if (data.size() == 6) {
      for (int i = 0; i < 3; ++i) data[3 + i].push_back((*s.accel_m_s2)[i]);
    }
    if (data[0].size() > 1) dt.push_back(s.t_s - previous_t);
    previous_t = s.t_s;
    if (progress && data[0].size() % 1000000 == 0) {
      std::fprintf(stderr, "\rreading %s: %zu M samples", a.log.c_str(), data[0].size() / 1000000);
    }
  }
  if (progress && data[0].size() >= 1000000) std::fprintf(stderr, "\n");
  cli::warn(reader.cut_last_row());
  if (data[0].size() < 100) {
    throw cli::UsageError(a.log + ": " + std::to_string(data[0].size()) +
                          " samples: the Allan deviation needs a long rest (hours for B and K)");
  }
  // The sample period is measured: the median interval. Allan deviation assumes it is uniform.
  const double tau0 = median(dt);
  const auto [lo, hi] = std::minmax_element(dt.begin(), dt.end());
  if (*hi > 1.5 * tau0 || *lo < 0.5 * tau0) {
    std::fprintf(stderr,
                 "warning: %s: sample intervals range over %.3g..%.3g s around a median of %.3g "
                 "s; the Allan deviation assumes uniform sampling\n",
                 a.log.c_str(), *lo, *hi, tau0);
  }
  const auto m = log_spaced_cluster_sizes(data[0].size());
  const char* names[] = {"gx", "gy", "gz", "ax", "ay", "az"};
  std::vector<Axis> axes;
  for (std::size_t k = 0; k < data.size(); ++k) {
    if (progress) std::fprintf(stderr, "\rcomputing %s (%zu of %zu)", names[k], k + 1, data.size());
    Axis axis{names[k], overlapping_allan_deviation(data[k], tau0, m), {}};
    axis.noise = fit_noise_parameters(axis.curve);
    axes.push_back(std::move(axis));
  }
  if (progress) std::fprintf(stderr, "\n");

  std::printf(
      "%zu samples at %.6g Hz (median interval %.6g s), %zu cluster times from %.3g to %.3g s\n",
      data[0].size(), 1.0 / tau0, tau0, axes[0].curve.tau_s.size(), axes[0].curve.tau_s.front(),
      axes[0].curve.tau_s.back());
  std::printf(
      "axis  N (unit/sqrt(Hz))  B (unit)      at tau (s)  K (unit/s/sqrt(Hz))   "
      "[gyro: rad/s; accel: m/s^2]\n");
  for (const auto& x : axes) {
    std::printf("%-4s  %-17.4e  %-12.4e  %-10.3g  %.4e\n", x.name.c_str(),
                x.noise.angle_random_walk, x.noise.bias_instability, x.noise.tau_at_minimum_s,
                x.noise.rate_random_walk);
  }
  if (!a.csv.empty()) {
    std::string text = "tau_s";
    for (const auto& x : axes) text += "," + x.name;
    text += "\n";
    char buf[40];
    for (std::size_t i = 0; i < axes[0].curve.tau_s.size(); ++i) {
      std::snprintf(buf, sizeof buf, "%.9g", axes[0].curve.tau_s[i]);
      text += buf;
      for (const auto& x : axes) {
        std::snprintf(buf, sizeof buf, ",%.9g", x.curve.adev[i]);
        text += buf;
      }
      text += "\n";
    }
    write_file_replacing(a.csv, text);
  }
  if (!a.svg.empty()) write_file_replacing(a.svg, svg_plot(axes, "Allan deviation of " + a.log));
  if (!a.kalibr.empty()) {
    // The worst axis of each sensor, as Kalibr takes one number per sensor.
    const auto worst = [&](std::size_t first, double NoiseParameters::*field) {
      double v = std::numeric_limits<double>::quiet_NaN();
      for (std::size_t k = first; k < first + 3 && k < axes.size(); ++k) {
        const double x = axes[k].noise.*field;
        if (std::isfinite(x) && !(x <= v)) v = x;
      }
      return v;
    };
    char buf[1024];
    std::snprintf(buf, sizeof buf,
                  "# Kalibr IMU noise model from imutrack allan %s\n"
                  "# continuous-time densities; worst axis of each sensor; nan: not observable "
                  "in this recording (record longer)\n"
                  "rostopic: /imu0\n"
                  "update_rate: %.6g  # Hz\n"
                  "gyroscope_noise_density: %.6e  # rad/s/sqrt(Hz)\n"
                  "gyroscope_random_walk: %.6e  # rad/s^2/sqrt(Hz)\n"
                  "accelerometer_noise_density: %.6e  # m/s^2/sqrt(Hz)\n"
                  "accelerometer_random_walk: %.6e  # m/s^3/sqrt(Hz)\n",
                  a.log.c_str(), 1.0 / tau0, worst(0, &NoiseParameters::angle_random_walk),
                  worst(0, &NoiseParameters::rate_random_walk),
                  worst(3, &NoiseParameters::angle_random_walk),
                  worst(3, &NoiseParameters::rate_random_walk));
    write_file_replacing(a.kalibr, buf);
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
  cmd->add_option("--svg", a->svg, "Write a log-log plot with the fitted slopes");
  cmd->add_option("--kalibr", a->kalibr, "Write Kalibr's imu.yaml noise fields");

  return [a] { return run_allan(*a); };
}

}  // namespace imutrack
