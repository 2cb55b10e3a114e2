// Allan deviation of a recording at rest, every gyro (and accel) axis, with the noise parameters
// read off each curve, and the three files `imutrack allan` writes of it: the curves as CSV, a
// log-log plot as SVG, and Kalibr's IMU noise model (YAML).
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "imutrack/calibration/allan_deviation.hpp"
#include "imutrack/logs/column_layout.hpp"
#include "imutrack/logs/sample_source.hpp"
#include "imutrack/tracker/rest_bias.hpp"

namespace imutrack {

struct AllanAxis {
  std::string name;  ///< gx, gy, gz, ax, ay, az
  AllanCurve curve;
  NoiseParameters noise;
};

struct RestLogAllan {
  std::size_t samples = 0;
  double tau0_s = 0.0;             ///< the sample period: the median interval, seconds
  double shortest_interval_s = 0;  ///< Allan deviation assumes uniform sampling: how far from it
  double longest_interval_s = 0;
  std::vector<AllanAxis> axes;  ///< gyro x, y, z, then accel x, y, z when the log has it
  std::string cut_last_row;     ///< the log's cut last row, not read (see SampleSource)
  std::string columns_note;     ///< how the log's columns were read (see SampleSource)
};

/// Reads the sample log at `path` (plain or .gz), which must be at rest throughout, and computes
/// each axis's overlapping Allan deviation at log-spaced cluster times and its noise parameters.
/// A reading that is not finite or beyond any IMU's range, or fewer than 100 samples, throw
/// std::invalid_argument naming the log (every sample of the rest is needed: none is skipped);
/// bad rows throw IoError. on_progress, if set, is told what is being done ("reading LOG: 3 M
/// samples", "computing gy (2 of 6)") as it goes, for logs of hours.
/// window, if set, keeps only the samples with window->begin_s ≤ t ≤ window->end_s (the rest of
/// a longer log); none there is std::invalid_argument too.
/// columns, if given, reads the log's columns by it (see SampleLogReader).
RestLogAllan allan_of_rest_log(const std::string& path,
                               const std::optional<TimeWindow>& window = std::nullopt,
                               const std::function<void(std::string_view)>& on_progress = {},
                               const ColumnLayout* columns = nullptr);

/// The same, of samples from any source (a bag's or MCAP file's topic): path names it in the
/// diagnostics.
RestLogAllan allan_of_rest_samples(SampleSource& samples, const std::string& path,
                                   const std::optional<TimeWindow>& window = std::nullopt,
                                   const std::function<void(std::string_view)>& on_progress = {});

/// The curves as CSV: tau_s,gx,gy,gz[,ax,ay,az], one row per cluster time.
std::string allan_curves_csv(const RestLogAllan& allan);
/// A log-log plot: one polyline per axis, the fitted ±½ slopes dashed in the same colour.
std::string allan_svg(const std::vector<AllanAxis>& axes, const std::string& title);
/// Kalibr's IMU noise model (imu.yaml): continuous-time densities of the worst axis of each
/// sensor, and the log's measured rate. A figure no axis of a sensor lets fit (the curve never
/// falls at −½ or never rises at +½ within the recording) is YAML's `.nan` (a bare `nan` is a
/// string to YAML), and named in `unfitted`.
struct KalibrNoiseModel {
  std::string yaml;
  std::vector<std::string> unfitted;  ///< e.g. "gyroscope_random_walk"
};
KalibrNoiseModel kalibr_imu_yaml(const RestLogAllan& allan, const std::string& source,
                                 const std::string& rostopic = "/imu0");

}  // namespace imutrack
