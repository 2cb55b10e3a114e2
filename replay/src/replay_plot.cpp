#include "imutrack/replay/replay_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "imutrack/tracker/estimate.hpp"

namespace imutrack {

namespace {

constexpr double kWidth = 900, kLeft = 70, kRight = 20, kTop = 64, kPanelHeight = 260,
                 kPanelGap = 50, kBottom = 60;

struct Series {
  int index;  ///< into the bucket's values
  const char* name;
  const char* color;
};
struct Panel {
  const char* y_label;
  std::vector<Series> series;
};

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

void ReplayPlot::add(double t_s, const std::array<double, 6>& values, std::uint32_t status) {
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

std::string ReplayPlot::svg(const std::string& title) const {
  std::vector<Panel> panels;
  if (kind_ == Kind::error) {
    panels.push_back(
        {"error (deg)",
         {{0, "total", "#d62728"}, {1, "heading", "#1f77b4"}, {2, "inclination", "#2ca02c"}}});
  } else {
    panels.push_back(
        {"angle (deg)", {{0, "roll", "#d62728"}, {1, "pitch", "#2ca02c"}, {2, "yaw", "#1f77b4"}}});
    panels.push_back(
        {"gyro bias (mrad/s)", {{3, "x", "#d62728"}, {4, "y", "#2ca02c"}, {5, "z", "#1f77b4"}}});
  }
  const double height =
      kTop + static_cast<double>(panels.size()) * (kPanelHeight + kPanelGap) - kPanelGap + kBottom;
  std::string s =
      "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" "
      "width=\"" +
      number(kWidth, 0) + "\" height=\"" + number(height, 0) +
      "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  s += "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  // The title's lines, the first larger.
  double title_y = 22;
  for (std::size_t start = 0, line = 0; start <= title.size(); ++line) {
    const std::size_t end = std::min(title.find('\n', start), title.size());
    s += "<text x=\"" + number(kWidth / 2, 0) + "\" y=\"" + number(title_y, 0) +
         "\" text-anchor=\"middle\" font-size=\"" + (line == 0 ? "15" : "13") + "\">" +
         escape(title.substr(start, end - start)) + "</text>\n";
    title_y += 18;
    start = end + 1;
  }
  if (buckets_.empty()) return s + "<text x=\"70\" y=\"80\">no rows</text>\n</svg>\n";

  const double t0 = buckets_.front().t0_s;
  const double t1 = std::max(buckets_.back().t1_s, t0 + 1e-9);
  const double plot_w = kWidth - kLeft - kRight;
  const auto x_of = [&](double t) { return kLeft + (t - t0) / (t1 - t0) * plot_w; };

  for (std::size_t p = 0; p < panels.size(); ++p) {
    const Panel& panel = panels[p];
    const double top = kTop + static_cast<double>(p) * (kPanelHeight + kPanelGap);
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
    hi += pad;
    if (kind_ != Kind::error) lo -= pad;
    const auto y_of = [&](double v) { return top + (hi - v) / (hi - lo) * kPanelHeight; };

    // Flag bands, one run of buckets at a time, behind everything.
    for (const Shade& shade : kShades) {
      for (std::size_t i = 0; i < buckets_.size();) {
        if (!(buckets_[i].status & shade.flag)) {
          ++i;
          continue;
        }
        std::size_t j = i;
        while (j + 1 < buckets_.size() && (buckets_[j + 1].status & shade.flag)) ++j;
        const double xa = x_of(buckets_[i].t0_s), xb = std::max(x_of(buckets_[j].t1_s), xa + 1);
        s += "<rect x=\"" + number(xa, 1) + "\" y=\"" + number(top, 1) + "\" width=\"" +
             number(xb - xa, 1) + "\" height=\"" + number(kPanelHeight, 1) + "\" fill=\"" +
             shade.color + "\" fill-opacity=\"0.12\"/>\n";
        i = j + 1;
      }
    }
    // Axes, grid and ticks.
    s += "<rect x=\"" + number(kLeft, 1) + "\" y=\"" + number(top, 1) + "\" width=\"" +
         number(plot_w, 1) + "\" height=\"" + number(kPanelHeight, 1) +
         "\" fill=\"none\" stroke=\"black\"/>\n";
    const double ys = tick_step(hi - lo, 5);
    for (double v = std::ceil(lo / ys) * ys; v <= hi; v += ys) {
      const double y = y_of(v);
      s += "<line x1=\"" + number(kLeft, 1) + "\" x2=\"" + number(kLeft + plot_w, 1) + "\" y1=\"" +
           number(y, 1) + "\" y2=\"" + number(y, 1) + "\" stroke=\"#ddd\"/>\n";
      s += "<text x=\"" + number(kLeft - 6, 1) + "\" y=\"" + number(y + 4, 1) +
           "\" text-anchor=\"end\">" + number(std::abs(v) < ys / 2 ? 0.0 : v, decimals_for(ys)) +
           "</text>\n";
    }
    const double xs = tick_step(t1 - t0, 8);
    for (double t = std::ceil(t0 / xs) * xs; t <= t1; t += xs) {
      const double x = x_of(t);
      s += "<line x1=\"" + number(x, 1) + "\" x2=\"" + number(x, 1) + "\" y1=\"" +
           number(top + kPanelHeight, 1) + "\" y2=\"" + number(top + kPanelHeight + 5, 1) +
           "\" stroke=\"black\"/>\n";
      s += "<text x=\"" + number(x, 1) + "\" y=\"" + number(top + kPanelHeight + 18, 1) +
           "\" text-anchor=\"middle\">" + number(t, decimals_for(xs)) + "</text>\n";
    }
    s += "<text transform=\"translate(16," + number(top + kPanelHeight / 2, 1) +
         ") rotate(-90)\" text-anchor=\"middle\">" + escape(panel.y_label) + "</text>\n";
    // Each series: its range per bucket as a band, its greatest values as a line.
    for (std::size_t k = 0; k < panel.series.size(); ++k) {
      const Series& ser = panel.series[k];
      std::string upper, lower;
      for (const Bucket& b : buckets_) {
        if (!std::isfinite(b.hi[ser.index]) || !std::isfinite(b.lo[ser.index])) continue;
        const std::string x = number(x_of(0.5 * (b.t0_s + b.t1_s)), 1);
        upper += x + "," + number(y_of(b.hi[ser.index]), 1) + " ";
        lower = x + "," + number(y_of(b.lo[ser.index]), 1) + " " + lower;
      }
      s += std::string("<polygon points=\"") + upper + lower + "\" fill=\"" + ser.color +
           "\" fill-opacity=\"0.25\" stroke=\"none\"/>\n";
      s += std::string("<polyline points=\"") + upper + "\" fill=\"none\" stroke=\"" + ser.color +
           "\" stroke-width=\"1.2\"><title>" + ser.name + "</title></polyline>\n";
      s += std::string("<text x=\"") + number(kLeft + plot_w - 10, 1) + "\" y=\"" +
           number(top + 16 + 15 * static_cast<double>(k), 1) + "\" text-anchor=\"end\" fill=\"" +
           ser.color + "\">" + ser.name + "</text>\n";
    }
  }
  // The flags' legend and the time axis' name under the last panel.
  const double bottom = height - kBottom;
  double x = kLeft;
  for (const Shade& shade : kShades) {
    s += "<rect x=\"" + number(x, 1) + "\" y=\"" + number(bottom + 32, 1) +
         "\" width=\"12\" height=\"12\" fill=\"" + shade.color + "\" fill-opacity=\"0.3\"/>\n";
    s += "<text x=\"" + number(x + 16, 1) + "\" y=\"" + number(bottom + 42, 1) + "\">" +
         shade.name + "</text>\n";
    x += 130;
  }
  s += "<text x=\"" + number(kLeft + plot_w, 1) + "\" y=\"" + number(bottom + 42, 1) +
       "\" text-anchor=\"end\">time (s)</text>\n";
  return s + "</svg>\n";
}

}  // namespace imutrack
