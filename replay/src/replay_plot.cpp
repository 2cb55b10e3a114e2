#include "imutrack/replay/replay_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "imutrack/tracker/estimate.hpp"

namespace imutrack {

namespace {

constexpr double kWidth = 900, kLeft = 70, kRight = 20, kTop = 64, kPanelHeight = 260,
                 kPanelGap = 50, kBottom = 60, kPlotWidth = kWidth - kLeft - kRight;

// The drift correction's flags, as shaded bands.
struct Shade {
  std::uint32_t flag;
  const char* name;
  const char* color;
};
constexpr Shade kShades[] = {{kStatusAtRest, "at rest", "#2ca02c"},
                             {kStatusAccelRejected, "accel rejected", "#ff7f0e"},
                             {kStatusMagRejected, "mag rejected", "#9467bd"}};

std::string number(double x, int decimals = 3) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, x);
  return text;
}

std::string escape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// A tick step of 1, 2 or 5 times a power of ten giving about `count` ticks over span.
double tick_step(double span, int count) {
  const double raw = span / count;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0}) {
    if (raw <= m * power) return m * power;
  }
  return 10 * power;
}

int decimals_for(double step) {
  return step >= 1 ? 0 : static_cast<int>(std::ceil(-std::log10(step)));
}

}  // namespace

double ReplayPlot::TimeAxis::x(double t) const {
  return kLeft + (t - t0) / (t1 - t0) * kPlotWidth;
}

double ReplayPlot::ValueAxis::y(double top, double v) const {
  return top + (hi - v) / (hi - lo) * kPanelHeight;
}

// Roll and yaw go on past ±180° instead of jumping across the panel: each is moved by whole turns
// to within half a turn of the row before.
void ReplayPlot::unwrap_angles(std::array<double, 6>& values) {
  if (kind_ != Kind::attitude) return;
  for (const int k : {0, 2}) {
    if (!std::isfinite(values[k])) continue;
    if (std::isfinite(last_angle_deg_[k]))
      values[k] += 360.0 * std::round((last_angle_deg_[k] - values[k]) / 360.0);
    last_angle_deg_[k] = values[k];
  }
}

void ReplayPlot::add(double t_s, std::array<double, 6> values, std::uint32_t status) {
  unwrap_angles(values);
  ++rows_;
  if (buckets_.empty() || rows_in_last_ == rows_per_bucket_) {
    if (buckets_.size() == 2 * kMaxBuckets) merge_pairs();
    buckets_.push_back({t_s, t_s, values, values, status});
    rows_in_last_ = 1;
    return;
  }
  Bucket& b = buckets_.back();
  b.t1_s = t_s;
  for (std::size_t i = 0; i < values.size(); ++i) {
    b.lo[i] = std::min(b.lo[i], values[i]);
    b.hi[i] = std::max(b.hi[i], values[i]);
  }
  b.status |= status;
  ++rows_in_last_;
}

void ReplayPlot::merge_pairs() {
  std::vector<Bucket> merged(buckets_.size() / 2);
  for (std::size_t i = 0; i < merged.size(); ++i) {
    const Bucket &a = buckets_[2 * i], &b = buckets_[2 * i + 1];
    Bucket& m = merged[i];
    m.t0_s = a.t0_s;
    m.t1_s = b.t1_s;
    for (std::size_t k = 0; k < m.lo.size(); ++k) {
      m.lo[k] = std::min(a.lo[k], b.lo[k]);
      m.hi[k] = std::max(a.hi[k], b.hi[k]);
    }
    m.status = a.status | b.status;
  }
  buckets_ = std::move(merged);
  rows_per_bucket_ *= 2;
}

std::vector<ReplayPlot::Panel> ReplayPlot::panels() const {
  if (kind_ == Kind::error) {
    return {{"error (deg)",
             {{0, "total", "#d62728"}, {1, "heading", "#1f77b4"}, {2, "inclination", "#2ca02c"}}}};
  }
  return {{"angle (deg)", {{0, "roll", "#d62728"}, {1, "pitch", "#2ca02c"}, {2, "yaw", "#1f77b4"}}},
          {"gyro bias (deg/s)", {{3, "x", "#d62728"}, {4, "y", "#2ca02c"}, {5, "z", "#1f77b4"}}}};
}

std::string ReplayPlot::svg(const std::string& title) const {
  const std::vector<Panel> panels = this->panels();
  const double height =
      kTop + static_cast<double>(panels.size()) * (kPanelHeight + kPanelGap) - kPanelGap + kBottom;
  std::string s =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" "
      "width=\"" +
      number(kWidth, 0) + "\" height=\"" + number(height, 0) +
      "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  s += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  if (buckets_.empty())
    return s + title_lines(title) + "<text x=\"70\" y=\"80\">no rows</text>\n</svg>\n";
  // Time counts from the log's first sample: epoch times would label the axis 1703340050.
  const double t0 = buckets_.front().t0_s;
  const double origin = std::isfinite(origin_s_) ? origin_s_ : t0;
  const bool offset = std::abs(origin) >= 5e-4;
  s += title_lines(offset ? title + "\ntime from t = " + number(origin, 3) + " s, the first sample"
                          : title);
  const TimeAxis time{t0, std::max(buckets_.back().t1_s, t0 + 1e-9), origin};
  for (std::size_t p = 0; p < panels.size(); ++p) {
    s += panel_svg(panels[p], kTop + static_cast<double>(p) * (kPanelHeight + kPanelGap), time);
  }
  return s + legend_svg(height - kBottom, offset) + "</svg>\n";
}

// The title's lines, the first larger.
std::string ReplayPlot::title_lines(const std::string& title) {
  std::string s;
  double y = 22;
  for (std::size_t start = 0, line = 0; start <= title.size(); ++line) {
    const std::size_t end = std::min(title.find('\n', start), title.size());
    s += "<text x=\"" + number(kWidth / 2, 0) + "\" y=\"" + number(y, 0) +
         "\" text-anchor=\"middle\" font-size=\"" + (line == 0 ? "15" : "13") + "\">" +
         escape(title.substr(start, end - start)) + "</text>\n";
    y += 18;
    start = end + 1;
  }
  return s;
}

// The range of a panel's series, padded; an error axis starts at 0.
ReplayPlot::ValueAxis ReplayPlot::value_axis(const Panel& panel) const {
  double lo = INFINITY, hi = -INFINITY;
  for (const Bucket& b : buckets_) {
    for (const Series& ser : panel.series) {
      if (std::isfinite(b.lo[ser.index])) lo = std::min(lo, b.lo[ser.index]);
      if (std::isfinite(b.hi[ser.index])) hi = std::max(hi, b.hi[ser.index]);
    }
  }
  if (!(lo <= hi)) lo = 0, hi = 1;
  if (kind_ == Kind::error) lo = 0;
  if (hi - lo < 1e-9) hi = lo + 1;
  const double pad = 0.05 * (hi - lo);
  return {kind_ == Kind::error ? lo : lo - pad, hi + pad};
}

// The flags' bands, one run of buckets at a time, behind everything.
std::string ReplayPlot::bands_svg(double top, const TimeAxis& time) const {
  std::string s;
  for (const Shade& shade : kShades) {
    if (!(shade.flag & possible_flags_)) continue;
    for (std::size_t i = 0; i < buckets_.size();) {
      if (!(buckets_[i].status & shade.flag)) {
        ++i;
        continue;
      }
      std::size_t j = i;
      while (j + 1 < buckets_.size() && (buckets_[j + 1].status & shade.flag)) ++j;
      const double xa = time.x(buckets_[i].t0_s), xb = std::max(time.x(buckets_[j].t1_s), xa + 1);
      s += "<rect x=\"" + number(xa, 1) + "\" y=\"" + number(top, 1) + "\" width=\"" +
           number(xb - xa, 1) + "\" height=\"" + number(kPanelHeight, 1) + "\" fill=\"" +
           shade.color + "\" fill-opacity=\"0.12\"/>\n";
      i = j + 1;
    }
  }
  return s;
}

// The frame, the grid and the ticks; time ticks counted from the origin.
std::string ReplayPlot::axes_svg(double top, const TimeAxis& time, const ValueAxis& v,
                                 const char* y_label) {
  std::string s = "<rect x=\"" + number(kLeft, 1) + "\" y=\"" + number(top, 1) + "\" width=\"" +
                  number(kPlotWidth, 1) + "\" height=\"" + number(kPanelHeight, 1) +
                  "\" fill=\"none\" stroke=\"black\"/>\n";
  const double ys = tick_step(v.hi - v.lo, 5);
  for (double value = std::ceil(v.lo / ys) * ys; value <= v.hi; value += ys) {
    const double y = v.y(top, value);
    s += "<line x1=\"" + number(kLeft, 1) + "\" x2=\"" + number(kLeft + kPlotWidth, 1) +
         "\" y1=\"" + number(y, 1) + "\" y2=\"" + number(y, 1) + "\" stroke=\"#ddd\"/>\n";
    s += "<text x=\"" + number(kLeft - 6, 1) + "\" y=\"" + number(y + 4, 1) +
         "\" text-anchor=\"end\">" +
         number(std::abs(value) < ys / 2 ? 0.0 : value, decimals_for(ys)) + "</text>\n";
  }
  const double xs = tick_step(time.t1 - time.t0, 8);
  for (double since = std::ceil((time.t0 - time.origin) / xs) * xs; since <= time.t1 - time.origin;
       since += xs) {
    const double x = time.x(time.origin + since), bottom = top + kPanelHeight;
    s += "<line x1=\"" + number(x, 1) + "\" x2=\"" + number(x, 1) + "\" y1=\"" + number(bottom, 1) +
         "\" y2=\"" + number(bottom + 5, 1) + "\" stroke=\"black\"/>\n";
    s += "<text x=\"" + number(x, 1) + "\" y=\"" + number(bottom + 18, 1) +
         "\" text-anchor=\"middle\">" + number(since, decimals_for(xs)) + "</text>\n";
  }
  return s + "<text transform=\"translate(16," + number(top + kPanelHeight / 2, 1) +
         ") rotate(-90)\" text-anchor=\"middle\">" + escape(y_label) + "</text>\n";
}

// Each series: its range per bucket as a band, its greatest values as a line, its name.
std::string ReplayPlot::series_svg(const Panel& panel, double top, const TimeAxis& time,
                                   const ValueAxis& v) const {
  std::string s;
  for (std::size_t k = 0; k < panel.series.size(); ++k) {
    const Series& ser = panel.series[k];
    std::string upper, lower;
    for (const Bucket& b : buckets_) {
      if (!std::isfinite(b.hi[ser.index]) || !std::isfinite(b.lo[ser.index])) continue;
      const std::string x = number(time.x(0.5 * (b.t0_s + b.t1_s)), 1);
      upper += x + "," + number(v.y(top, b.hi[ser.index]), 1) + " ";
      lower = x + "," + number(v.y(top, b.lo[ser.index]), 1) + " " + lower;
    }
    s += std::string("<polygon points=\"") + upper + lower + "\" fill=\"" + ser.color +
         "\" fill-opacity=\"0.25\" stroke=\"none\"/>\n";
    s += std::string("<polyline points=\"") + upper + "\" fill=\"none\" stroke=\"" + ser.color +
         "\" stroke-width=\"1.2\"><title>" + ser.name + "</title></polyline>\n";
    s += std::string("<text x=\"") + number(kLeft + kPlotWidth - 10, 1) + "\" y=\"" +
         number(top + 16 + 15 * static_cast<double>(k), 1) + "\" text-anchor=\"end\" fill=\"" +
         ser.color + "\">" + ser.name + "</text>\n";
  }
  return s;
}

std::string ReplayPlot::panel_svg(const Panel& panel, double top, const TimeAxis& time) const {
  const ValueAxis v = value_axis(panel);
  return bands_svg(top, time) + axes_svg(top, time, v, panel.y_label) +
         series_svg(panel, top, time, v);
}

// The legend of the flags this run's mode can raise, and the time axis' name, under the last
// panel.
std::string ReplayPlot::legend_svg(double bottom, bool offset) const {
  std::string s;
  double x = kLeft;
  for (const Shade& shade : kShades) {
    if (!(shade.flag & possible_flags_)) continue;
    s += "<rect x=\"" + number(x, 1) + "\" y=\"" + number(bottom + 32, 1) +
         "\" width=\"12\" height=\"12\" fill=\"" + shade.color + "\" fill-opacity=\"0.3\"/>\n";
    s += "<text x=\"" + number(x + 16, 1) + "\" y=\"" + number(bottom + 42, 1) + "\">" +
         shade.name + "</text>\n";
    x += 130;
  }
  return s + "<text x=\"" + number(kLeft + kPlotWidth, 1) + "\" y=\"" + number(bottom + 42, 1) +
         "\" text-anchor=\"end\">" + (offset ? "time since the first sample (s)" : "time (s)") +
         "</text>\n";
}

}  // namespace imutrack
