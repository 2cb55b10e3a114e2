// `imutrack replay`: the tracker run over a recorded sample log as fast as the machine allows, with
// the estimates written as orientation CSV (at every sample, or resampled at query times) and,
// given ground truth, scored the BROAD way.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "imutrack/bags/topic_sample_source.hpp"
#include "imutrack/drivers/protocols/decoder.hpp"
#include "imutrack/logs/orientation_writer.hpp"
#include "imutrack/logs/regular_clock_fit.hpp"
#include "imutrack/logs/sample_source.hpp"
#include "imutrack/replay/orientation_error.hpp"
#include "imutrack/tracker/rest_bias.hpp"
#include "imutrack/tracker/tracker.hpp"

namespace imutrack {

/// How the estimate's world frame is matched to the truth's before scoring.
enum class ScoreAlignment {
  /// Rotate the estimate's world frame onto the truth's at the first scored row. Needed whenever
  /// the estimate's heading is arbitrary (gyro-only, 6D), as the BROAD figures for those are made.
  first_scored_row,
  none,  ///< score the estimate as it is
  /// none in 9D (its world frame is x east, y magnetic north, z up, as BROAD's truth), else
  /// first_scored_row.
  automatic,
};

struct ReplayOptions {
  /// sample log (plain or .gz, "-" for standard input), or a ROS 1 bag or MCAP file
  std::string log_path;
  /// A bag's or MCAP file's IMU and magnetometer topics (bags/topic_sample_source.hpp).
  bags::TopicSelection topics;
  /// When set, log_path is a raw capture or plain binary dump of this protocol, decoded on the way.
  std::string protocol;
  DecoderOptions protocol_options;  ///< the ascii layout
  /// Without a protocol: the sample log's columns in order with their units (--columns,
  /// logs/column_layout.hpp); empty: by name (t_s,gx,... or a header recognised).
  std::string columns;
  /// Without a protocol: how the sample log's time column is read (regular_clock_fit.hpp):
  /// automatic re-times it onto a fitted regular clock where it is rounded, repeated or stamped in
  /// bursts after stalls; regular everywhere; as_given never (its times must then increase).
  TimeBase time_base = TimeBase::automatic;
  std::string output_path;  ///< orientation output ("-" for standard output); empty: none
  OrientationFormat format = OrientationFormat::csv;  ///< of the output (orientation_writer.hpp)
  bool euler = false;     ///< add roll, pitch, yaw in degrees to csv and jsonl output
  TrackerParams tracker;  ///< integrator, bias, gyro matrix, initial orientation, gap limit
  /// When set, the bias is the mean gyro over this window of the log (an initial rest), read in a
  /// first pass; it replaces tracker.gyro_bias_rad_s.
  std::optional<TimeWindow> bias_window;
  bool init_from_truth = false;  ///< initial orientation: the truth's first valid row
  std::string truth_path;        ///< truth log to score against; empty: no scoring
  /// Score against the orientation the log's own IMU messages carry (a bag or MCAP file's
  /// sensor_msgs/Imu orientation, bags/message_truth_source.hpp) instead of a truth log.
  bool truth_from_message = false;
  std::string segments_path;  ///< score only inside these segments; empty: every valid row
  /// The truth rows that were scored, turned into the estimates' world frame by the alignment
  /// the score used, written in `format` (truth_writer.hpp): what evo compares the output with.
  /// Needs truth_path; empty: none.
  std::string truth_output_path;
  std::string at_path;  ///< write estimates at these query times instead of at every sample
  /// When > 0, write estimates on a regular grid at this rate instead of at every sample, Hz: at
  /// the multiples of 1/rate_hz from the first estimate's time to the last's, by slerp.
  double rate_hz = 0.0;
  /// A picture of the run (replay_plot.hpp): the error against time with a truth log, else the
  /// orientation and bias; empty: none.
  std::string svg_path;
  ScoreAlignment alignment = ScoreAlignment::automatic;
  /// Forward-backward smoothing over the whole log (forward_backward_smoother.hpp), spooled to a
  /// temporary file in $TMPDIR (else /tmp) first: the most accurate answer, not a causal one.
  /// Gyro mode is unaffected.
  bool offline = false;
  /// A pipeline of three threads: the log read and parsed on one (prefetching_sample_source.hpp),
  /// the tracker on this one, the outputs resampled, scored and written on a third: the same
  /// results, sooner on two cores or more. --batch turns it off: its logs already fill the cores.
  bool pipelined = true;
  /// Called with every sample's estimate as it is made (the live tracker's or the smoother's),
  /// before any resampling for the output: for a caller that keeps them (Python's replay()).
  /// Empty: none.
  std::function<void(const Estimate&)> on_estimate;
};

struct ReplayScore {
  RmsErrorAccumulator rms;             ///< over the scored rows, degrees
  std::uint64_t truth_rows = 0;        ///< rows read from the truth log
  std::uint64_t truth_valid_rows = 0;  ///< of those, without nan
  std::uint64_t segments = 0;          ///< segments given (0: none, every valid row is scored)
  /// Of the scored rows, how many had each of the drift correction's flags: why a recording
  /// scores as it does (a rest the bias was learned in, readings the filter did not use).
  std::uint64_t at_rest_rows = 0;
  std::uint64_t accel_rejected_rows = 0;
  std::uint64_t mag_rejected_rows = 0;
  std::optional<double> aligned_at_s;  ///< time of the row the world frames were aligned at
  Eigen::Quaterniond world_alignment = Eigen::Quaterniond::Identity();  ///< applied to estimates
};

struct ReplayReport {
  TrackerCounters counters;
  /// The log's t = 0 in UTC, ns since 1970, when it says (SampleSource::utc_start_ns): the MCAP
  /// output's times are this plus t (1970 plus t without it).
  std::optional<std::int64_t> utc_start_ns;
  TrackingMode mode = TrackingMode::gyro;           ///< the mode the tracker used
  ScoreAlignment alignment = ScoreAlignment::none;  ///< the alignment used (automatic resolved)
  /// The bias the tracker subtracted at the end (in 6D and 9D, as learned), raw units
  Eigen::Vector3d gyro_bias_rad_s = Eigen::Vector3d::Zero();
  std::uint64_t bias_window_samples = 0;  ///< samples averaged for it (with bias_window)
  Eigen::Vector3d bias_window_stddev_rad_s = Eigen::Vector3d::Zero();
  double first_t_s = 0.0;
  double last_t_s = 0.0;
  std::uint64_t rows_written = 0;  ///< orientation rows in the output
  Eigen::Quaterniond initial_orientation = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond final_orientation = Eigen::Quaterniond::Identity();
  std::optional<ReplayScore> score;  ///< with a truth log
  std::string cut_last_row;          ///< the log's cut last row, not read (see SampleSource)
  std::string columns_note;          ///< how the log's columns were read (see SampleSource)
  std::string time_note;             ///< how its time column was re-timed (see SampleSource)
};

/// Throws OptionError naming the fields of `options` that contradict each other or would have an
/// output destroy an input (std::invalid_argument for the tracker's parameters, by their names).
/// run_replay() calls it before it reads or writes anything.
void validate(const ReplayOptions& options);

/// Why the replay integrated no sample ("the log has no sample rows", "every sample was refused:
/// ..."), for an error; empty when it integrated some.
std::string why_nothing_integrated(const ReplayOptions& options, const ReplayReport& report);

/// The samples of options.log_path: a sample log (read and parsed on a thread of its own when
/// options.pipelined), or, when options.protocol is set, a DecodedSampleSource of its bytes.
/// Throws IoError, or OptionError for an unknown protocol or a bad column layout.
std::unique_ptr<SampleSource> open_samples(const ReplayOptions& options);

/// How far a replay is, for a progress line: the stage ("reading": samples read, total 0 as a log
/// does not say its length; "smoothing": --offline's estimates handed out, of total), every
/// kReplayProgressEvery samples.
using ReplayProgress =
    std::function<void(const char* stage, std::uint64_t done, std::uint64_t total)>;
inline constexpr std::uint64_t kReplayProgressEvery = 1u << 16;

/// Runs the replay. Throws IoError for bad input or output (naming file, line and column) and
/// OptionError for options that contradict each other or the data (validate(), a mode whose
/// readings the log lacks, a rate grid far finer than the log); output rows written before an
/// error stay complete and readable.
ReplayReport run_replay(const ReplayOptions& options, const ReplayProgress& progress = {});

}  // namespace imutrack
