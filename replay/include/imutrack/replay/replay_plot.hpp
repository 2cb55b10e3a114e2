// `imutrack replay --svg FILE`: a picture of the run, written without a plotting library.
//   with --truth   the error against time (total, heading, inclination, degrees), the score in
//                  the title;
//   without        roll, pitch and yaw (degrees, Z-Y-X; roll and yaw unwrapped, so a turn
//                  past ±180° goes on instead of jumping) above the gyro bias in use (°/s).
// Both shade the time where the drift correction was at rest, rejected the accelerometer or
// rejected the magnetometer (the estimate's flags), so a user sees why the error grew where it
// did; the legend names only the flags the run's mode can raise. Time counts from the log's
// first sample, whose time the title gives when it is not 0.
//
// A log of any length fits: the rows go into at most 2·kMaxBuckets time buckets, each keeping the
// least and greatest value of every series and the flags seen; when full, neighbours merge, so
// memory stays fixed and no spike is lost (each bucket's range is drawn).
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "imutrack/tracker/estimate.hpp"

namespace imutrack {

class ReplayPlot {
 public:
  enum class Kind {
    error,     ///< values: total, heading, inclination error, degrees
    attitude,  ///< values: roll, pitch, yaw, degrees; bias x, y, z, °/s
  };
  static constexpr std::size_t kMaxBuckets = 1024;

  explicit ReplayPlot(Kind kind) : kind_(kind) {}

  /// The StatusFlag bits of the drift correction the run can raise (its mode's): only these are
  /// shaded and named in the legend. Default: at rest, accel and mag rejected.
  void set_possible_flags(std::uint32_t flags) { possible_flags_ = flags; }
  /// The time the axis counts from, s: the log's first sample (default: the first row added).
  void set_time_origin(double t_s) { origin_s_ = t_s; }

  /// One row at t_s (increasing), its values as Kind says (error: the first three), and the
  /// estimate's StatusFlag bits.
  void add(double t_s, std::array<double, 6> values, std::uint32_t status);

  /// The SVG document, with title above the plot (escaped here; a newline starts a second line).
  std::string svg(const std::string& title) const;

  std::size_t rows() const { return rows_; }

 private:
  struct Bucket {
    double t0_s = 0, t1_s = 0;
    std::array<double, 6> lo{}, hi{};
    std::uint32_t status = 0;  ///< every flag seen in the bucket
  };
  struct Series {
    int index;  ///< into the bucket's values
    const char* name;
    const char* color;
  };
  struct Panel {
    const char* y_label;
    std::vector<Series> series;
  };
  struct TimeAxis {
    double t0, t1;  ///< the rows' span, s
    double origin;  ///< what the labels count from, s
    double x(double t) const;
  };
  struct ValueAxis {
    double lo, hi;
    double y(double top, double v) const;
  };
  void merge_pairs();
  void unwrap_angles(std::array<double, 6>& values);
  std::vector<Panel> panels() const;
  static std::string title_lines(const std::string& title);
  ValueAxis value_axis(const Panel& panel) const;
  std::string bands_svg(double top, const TimeAxis& time) const;
  static std::string axes_svg(double top, const TimeAxis& time, const ValueAxis& v,
                              const char* y_label);
  std::string series_svg(const Panel& panel, double top, const TimeAxis& time,
                         const ValueAxis& v) const;
  std::string panel_svg(const Panel& panel, double top, const TimeAxis& time) const;
  std::string legend_svg(double bottom, bool offset) const;

  Kind kind_;
  std::uint32_t possible_flags_ = kStatusAtRest | kStatusAccelRejected | kStatusMagRejected;
  std::array<double, 3> last_angle_deg_{NAN, NAN, NAN};  ///< roll, pitch, yaw of the row before
  double origin_s_ = NAN;  ///< what the time axis counts from, s (NaN: the first row)
  std::vector<Bucket> buckets_;
  std::size_t rows_per_bucket_ = 1;
  std::size_t rows_in_last_ = 0;
  std::size_t rows_ = 0;
};

}  // namespace imutrack
