#include "imutrack/calibration/allan_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "imutrack/calibration/median.hpp"
#include "imutrack/logs/csv_numbers.hpp"
#include "imutrack/logs/sample_log_reader.hpp"
#include "imutrack/tracker/plausible_reading.hpp"
#include "imutrack/tracker/tracker_params.hpp"

namespace imutrack {

namespace {

// The rates of every axis and the intervals between samples, refusing a reading no IMU gives.
struct RestRates {
  std::vector<std::vector<double>> axes;  ///< gyro x, y, z[, accel x, y, z]
  std::vector<double> intervals_s;
};

RestRates read_rest_rates(SampleSource& reader, const std::string& path,
                          const std::optional<TimeWindow>& window,
                          const std::function<void(std::string_view)>& on_progress) {
  RestRates r;
  double previous_t = 0;
  ImuSample s;
  const TrackerParams bounds;
  while (reader.next(s)) {
    // The first sample says whether the log has an accelerometer.
    if (r.axes.empty()) r.axes.resize(s.accel_m_s2 ? 6 : 3);
    if (window && (s.t_s < window->begin_s || s.t_s > window->end_s)) continue;
    const std::size_t n = r.axes[0].size();
    // The deviation needs every sample of the rest: a corrupted one is refused, not skipped.
    // (The reader has already refused a time that is not finite.)
    if (!within_range(s.gyro_rad_s, bounds.max_rate_rad_s) ||
        (r.axes.size() == 6 && !within_range(*s.accel_m_s2, bounds.max_specific_force_m_s2))) {
      char what[160];
      std::snprintf(what, sizeof what,
                    ": sample %zu (t = %g s): a reading not finite or beyond what an IMU "
                    "reports (%g rad/s, %g m/s^2)",
                    n + 1, s.t_s, bounds.max_rate_rad_s, bounds.max_specific_force_m_s2);
      throw std::invalid_argument(path + what);
    }
    for (int i = 0; i < 3; ++i) r.axes[i].push_back(s.gyro_rad_s[i]);
    if (r.axes.size() == 6) {
      for (int i = 0; i < 3; ++i) r.axes[3 + i].push_back((*s.accel_m_s2)[i]);
    }
    if (n > 0) r.intervals_s.push_back(s.t_s - previous_t);
    previous_t = s.t_s;
    if (on_progress && (n + 1) % 1000000 == 0) {
      on_progress("reading " + path + ": " + std::to_string((n + 1) / 1000000) + " M samples");
    }
  }
  return r;
}

}  // namespace

RestLogAllan allan_of_rest_log(const std::string& path, const std::optional<TimeWindow>& window,
                               const std::function<void(std::string_view)>& on_progress,
                               const ColumnLayout* columns) {
  SampleLogReader reader(path, columns);
  return allan_of_rest_samples(reader, path, window, on_progress);
}

RestLogAllan allan_of_rest_samples(SampleSource& reader, const std::string& path,
                                   const std::optional<TimeWindow>& window,
                                   const std::function<void(std::string_view)>& on_progress) {
  RestRates rates = read_rest_rates(reader, path, window, on_progress);
  if (rates.axes.empty()) rates.axes.resize(3);
  RestLogAllan allan;
  allan.cut_last_row = reader.cut_last_row();
  allan.columns_note = reader.columns_note();
  allan.samples = rates.axes[0].size();
  if (allan.samples < 100) {
    const std::string where = window ? " in " + format_shortest(window->begin_s) + ":" +
                                           format_shortest(window->end_s) + " s"
                                     : "";
    throw std::invalid_argument(path + ": " + std::to_string(allan.samples) + " samples" + where +
                                ": the Allan deviation needs a long rest (hours for B and K)");
  }
  // The sample period is measured: the median interval. Allan deviation assumes it is uniform.
  allan.tau0_s = median(rates.intervals_s);
  const auto [lo, hi] = std::minmax_element(rates.intervals_s.begin(), rates.intervals_s.end());
  allan.shortest_interval_s = *lo;
  allan.longest_interval_s = *hi;
  const auto m = log_spaced_cluster_sizes(allan.samples);
  const char* names[] = {"gx", "gy", "gz", "ax", "ay", "az"};
  for (std::size_t k = 0; k < rates.axes.size(); ++k) {
    if (on_progress) {
      on_progress(std::string("computing ") + names[k] + " (" + std::to_string(k + 1) + " of " +
                  std::to_string(rates.axes.size()) + ")");
    }
    AllanAxis axis{names[k], overlapping_allan_deviation(rates.axes[k], allan.tau0_s, m), {}};
    axis.noise = fit_noise_parameters(axis.curve);
    allan.axes.push_back(std::move(axis));
  }
  return allan;
}

std::string allan_curves_csv(const RestLogAllan& allan) {
  const auto& axes = allan.axes;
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
  return text;
}

KalibrNoiseModel kalibr_imu_yaml(const RestLogAllan& allan, const std::string& source,
                                 const std::string& rostopic) {
  const auto& axes = allan.axes;
  KalibrNoiseModel model;
  // The worst axis of each sensor, as Kalibr takes one number per sensor; YAML's .nan where no
  // axis gives one.
  const auto worst = [&](std::size_t first, double NoiseParameters::*field, const char* key) {
    double v = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t k = first; k < first + 3 && k < axes.size(); ++k) {
      const double x = axes[k].noise.*field;
      if (std::isfinite(x) && !(x <= v)) v = x;
    }
    if (std::isfinite(v)) {
      char number[32];
      std::snprintf(number, sizeof number, "%.6e", v);
      return std::string(number);
    }
    model.unfitted.emplace_back(key);
    return std::string(".nan");
  };
  const std::string gyro_n =
      worst(0, &NoiseParameters::angle_random_walk, "gyroscope_noise_density");
  const std::string gyro_k = worst(0, &NoiseParameters::rate_random_walk, "gyroscope_random_walk");
  const std::string accel_n =
      worst(3, &NoiseParameters::angle_random_walk, "accelerometer_noise_density");
  const std::string accel_k =
      worst(3, &NoiseParameters::rate_random_walk, "accelerometer_random_walk");
  // A YAML float always: "200" would be read as an integer.
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.6g", 1.0 / allan.tau0_s);
  if (std::string_view(rate).find_first_of(".en") == std::string_view::npos) {
    std::strcat(rate, ".0");
  }
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "# Kalibr IMU noise model from imutrack allan %s\n"
                "# continuous-time densities; worst axis of each sensor; .nan: not observable "
                "in this recording (record longer)\n"
                "rostopic: %s\n"
                "update_rate: %s  # Hz, measured: the median sample interval\n"
                "gyroscope_noise_density: %s  # rad/s/sqrt(Hz)\n"
                "gyroscope_random_walk: %s  # rad/s^2/sqrt(Hz)\n"
                "accelerometer_noise_density: %s  # m/s^2/sqrt(Hz)\n"
                "accelerometer_random_walk: %s  # m/s^3/sqrt(Hz)\n",
                source.c_str(), rostopic.c_str(), rate, gyro_n.c_str(), gyro_k.c_str(),
                accel_n.c_str(), accel_k.c_str());
  model.yaml = buf;
  return model;
}

namespace {

constexpr const char* kAxisColours[] = {"#d62728", "#2ca02c", "#1f77b4",
                                        "#ff7f0e", "#9467bd", "#8c564b"};

// The log-log plot's frame: the decades the curves span and the canvas, px.
struct AllanFrame {
  static constexpr double W = 820, H = 520, L = 90, R = 170, T = 40, B = 60;
  double lx0, lx1, ly0, ly1;  ///< log10 of the τ and deviation ranges, whole decades

  explicit AllanFrame(const std::vector<AllanAxis>& axes) {
    double tmin = 1e300, tmax = 0, amin = 1e300, amax = 0;
    for (const auto& a : axes) {
      for (std::size_t i = 0; i < a.curve.tau_s.size(); ++i) {
        tmin = std::min(tmin, a.curve.tau_s[i]), tmax = std::max(tmax, a.curve.tau_s[i]);
        if (a.curve.adev[i] > 0)
          amin = std::min(amin, a.curve.adev[i]), amax = std::max(amax, a.curve.adev[i]);
      }
    }
    lx0 = std::floor(std::log10(tmin)), lx1 = std::ceil(std::log10(tmax));
    ly0 = std::floor(std::log10(amin)), ly1 = std::ceil(std::log10(amax));
  }
  double px(double tau) const { return L + (std::log10(tau) - lx0) / (lx1 - lx0) * (W - L - R); }
  double py(double v) const { return H - B - (std::log10(v) - ly0) / (ly1 - ly0) * (H - T - B); }
};

// The decades' grid lines with their labels, and the axes' names.
std::string allan_grid(const AllanFrame& f) {
  using F = AllanFrame;
  char buf[256];
  std::string s;
  for (double d = f.lx0; d <= f.lx1; ++d) {
    std::snprintf(buf, sizeof buf,
                  "<line x1=\"%.1f\" y1=\"%g\" x2=\"%.1f\" y2=\"%g\" stroke=\"#ddd\"/><text "
                  "x=\"%.1f\" y=\"%g\" text-anchor=\"middle\">1e%g</text>\n",
                  f.px(std::pow(10, d)), F::T, f.px(std::pow(10, d)), F::H - F::B,
                  f.px(std::pow(10, d)), F::H - F::B + 18, d);
    s += buf;
  }
  for (double d = f.ly0; d <= f.ly1; ++d) {
    std::snprintf(buf, sizeof buf,
                  "<line x1=\"%g\" y1=\"%.1f\" x2=\"%g\" y2=\"%.1f\" stroke=\"#ddd\"/><text "
                  "x=\"%g\" y=\"%.1f\" text-anchor=\"end\">1e%g</text>\n",
                  F::L, f.py(std::pow(10, d)), F::W - F::R, f.py(std::pow(10, d)), F::L - 6,
                  f.py(std::pow(10, d)) + 4, d);
    s += buf;
  }
  std::snprintf(buf, sizeof buf,
                "<text x=\"%g\" y=\"%g\" text-anchor=\"middle\">τ (s)</text><text x=\"20\" "
                "y=\"%g\" transform=\"rotate(-90 20 %g)\" text-anchor=\"middle\">Allan deviation "
                "(rad/s; m/s²)</text>\n",
                (F::L + F::W - F::R) / 2, F::H - 16, (F::T + F::H - F::B) / 2,
                (F::T + F::H - F::B) / 2);
  return s + buf;
}

// One axis: its curve, the fitted slopes dashed (σ = N τ^−½, σ = K/√3 τ^½), its legend entry.
std::string allan_axis(const AllanFrame& f, const AllanAxis& a, std::size_t k) {
  using F = AllanFrame;
  const char* colour = kAxisColours[k % 6];
  char buf[256];
  std::string s = std::string("<polyline fill=\"none\" stroke=\"") + colour + "\" points=\"";
  for (std::size_t i = 0; i < a.curve.tau_s.size(); ++i) {
    if (a.curve.adev[i] <= 0) continue;
    std::snprintf(buf, sizeof buf, "%.1f,%.1f ", f.px(a.curve.tau_s[i]), f.py(a.curve.adev[i]));
    s += buf;
  }
  s += "\"/>\n";
  const auto dashed = [&](double exponent, double scale) {
    const double t0 = std::pow(10, f.lx0), t1 = std::pow(10, f.lx1);
    std::snprintf(buf, sizeof buf,
                  "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" "
                  "stroke-dasharray=\"5,4\" opacity=\"0.6\"/>\n",
                  f.px(t0), f.py(scale * std::pow(t0, exponent)), f.px(t1),
                  f.py(scale * std::pow(t1, exponent)), colour);
    s += buf;
  };
  if (std::isfinite(a.noise.angle_random_walk)) dashed(-0.5, a.noise.angle_random_walk);
  if (std::isfinite(a.noise.rate_random_walk))
    dashed(0.5, a.noise.rate_random_walk / std::sqrt(3.0));
  std::snprintf(buf, sizeof buf,
                "<line x1=\"%g\" y1=\"%zu\" x2=\"%g\" y2=\"%zu\" stroke=\"%s\" "
                "stroke-width=\"2\"/><text x=\"%g\" y=\"%zu\">%s</text>\n",
                F::W - F::R + 15, 64 + 20 * k, F::W - F::R + 40, 64 + 20 * k, colour,
                F::W - F::R + 46, 68 + 20 * k, a.name.c_str());
  return s + buf;
}

}  // namespace

std::string allan_svg(const std::vector<AllanAxis>& axes, const std::string& title) {
  using F = AllanFrame;
  const AllanFrame frame(axes);
  char buf[256];
  std::string s =
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"820\" height=\"520\" "
      "font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" "
      "height=\"100%\" fill=\"white\"/>\n";
  std::snprintf(buf, sizeof buf, "<text x=\"%g\" y=\"24\" font-size=\"15\">%s</text>\n", F::L,
                title.c_str());
  s += buf;
  s += allan_grid(frame);
  for (std::size_t k = 0; k < axes.size(); ++k) s += allan_axis(frame, axes[k], k);
  // The note in the legend's column, a line at a time, so it stays inside the canvas.
  const char* note[] = {"dashed: the fitted", "slopes −½ (N)", "and +½ (K)"};
  for (std::size_t line = 0; line < std::size(note); ++line) {
    std::snprintf(buf, sizeof buf, "<text x=\"%g\" y=\"%g\" fill=\"#555\">%s</text>\n",
                  F::W - F::R + 15,
                  74 + 20.0 * static_cast<double>(axes.size()) + 16.0 * static_cast<double>(line),
                  note[line]);
    s += buf;
  }
  return s + "</svg>\n";
}

}  // namespace imutrack
