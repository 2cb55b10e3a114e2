#include "replay_command.hpp"

#include <cstdio>
#include <map>
#include <memory>
#include <numbers>
#include <string>

#include "cli_values.hpp"
#include "imutrack/calibration/apply_calibration.hpp"
#include "imutrack/calibration/calibration_file.hpp"
#include "imutrack/logs/io_error.hpp"
#include "imutrack/logs/option_error.hpp"
#include "imutrack/replay/replay.hpp"
#include "number_validators.hpp"
#include "replay_batch_command.hpp"
#include "shown_units.hpp"
#include "terminal_progress.hpp"
#include "tracking_options.hpp"

namespace imutrack {

namespace {

struct ReplayArguments {
  ReplayOptions options;
  std::string bias;
  std::string bias_window;
  std::string init;
  std::string integrator = "first";
  std::string align = "auto";
  cli::TrackingOptions tracking;
  std::string calibration;
  std::string columns;  ///< --columns: the log's, or with --protocol ascii the lines'
  BatchArguments batch;
  std::string format = "csv";
  std::string time = "auto";
};

void print_report(std::FILE* out, const ReplayOptions& options, const ReplayReport& r) {
  const auto& c = r.counters;
  if (!r.columns_note.empty()) std::fprintf(out, "columns read as: %s\n", r.columns_note.c_str());
  if (!r.time_note.empty()) std::fprintf(out, "%s\n", r.time_note.c_str());
  std::fprintf(out, "replayed %llu samples of %s, t = %.6f .. %.6f s: %llu integrated",
               static_cast<unsigned long long>(c.samples), options.log_path.c_str(), r.first_t_s,
               r.last_t_s, static_cast<unsigned long long>(c.integrated));
  if (c.gaps) std::fprintf(out, ", %llu gaps", static_cast<unsigned long long>(c.gaps));
  if (c.rejected_non_finite) {
    std::fprintf(out, ", %llu refused (non-finite)",
                 static_cast<unsigned long long>(c.rejected_non_finite));
  }
  if (c.rejected_implausible) {
    std::fprintf(out, ", %llu refused (a rate beyond any IMU's range)",
                 static_cast<unsigned long long>(c.rejected_implausible));
  }
  if (c.state_restorations) {
    std::fprintf(out, ", %llu broken states restored",
                 static_cast<unsigned long long>(c.state_restorations));
  }
  std::fprintf(out, "\n");
  const bool learned = r.mode != TrackingMode::gyro && options.tracker.drift.estimate_bias;
  std::fprintf(out, "mode: %s\n", tracking_mode_name(r.mode));
  const Eigen::Vector3d b = r.gyro_bias_rad_s * cli::kDegPerRad;
  std::fprintf(out, "gyro bias: %.3f, %.3f, %.3f deg/s", b.x(), b.y(), b.z());
  if (learned)
    std::fprintf(out, " (learned, at the end%s", options.bias_window ? "; seeded with" : ")");
  if (options.bias_window) {
    std::fprintf(out, "%smean of %llu samples in %g:%g s)", learned ? " the " : " (",
                 static_cast<unsigned long long>(r.bias_window_samples),
                 options.bias_window->begin_s, options.bias_window->end_s);
  }
  std::fprintf(out, "\n");
  if (!r.score) return;
  const ReplayScore& s = *r.score;
  std::fprintf(out, "scored %llu of %llu valid truth rows",
               static_cast<unsigned long long>(s.rms.count()),
               static_cast<unsigned long long>(s.truth_valid_rows));
  if (s.segments)
    std::fprintf(out, " in %llu segments", static_cast<unsigned long long>(s.segments));
  if (s.aligned_at_s && r.alignment == ScoreAlignment::first_scored_row) {
    std::fprintf(out, ", world frame aligned to truth at t = %.6f s (by %.3f deg)", *s.aligned_at_s,
                 2.0 * std::atan2(s.world_alignment.vec().norm(), std::abs(s.world_alignment.w())) *
                     180.0 / std::numbers::pi);
  }
  std::fprintf(out, "\n");
  std::fprintf(out, "RMS error: total %.3f deg, heading %.3f deg, inclination %.3f deg\n",
               s.rms.total_deg(), s.rms.heading_deg(), s.rms.inclination_deg());
  if (r.mode == TrackingMode::gyro || s.rms.count() == 0) return;
  const auto percent = [&](std::uint64_t rows) {
    return 100.0 * static_cast<double>(rows) / static_cast<double>(s.rms.count());
  };
  std::fprintf(out, "of the scored rows: at rest %.1f%%, accel rejected %.1f%%",
               percent(s.at_rest_rows), percent(s.accel_rejected_rows));
  if (r.mode == TrackingMode::nine_d)
    std::fprintf(out, ", mag rejected %.1f%%", percent(s.mag_rejected_rows));
  std::fprintf(out, "\n");
}

// ReplayOptions' fields as replay's flags spell them (OptionError names the fields).
std::string replay_flag(std::string_view field) {
  static const std::map<std::string_view, std::string_view> flags{
      {"log_path", "LOG"},
      {"output_path", "-o"},
      {"svg_path", "--svg"},
      {"truth_path", "--truth"},
      {"segments_path", "--segments"},
      {"truth_output_path", "--truth-output"},
      {"at_path", "--at"},
      {"rate_hz", "--rate"},
      {"euler", "--euler"},
      {"format", "--format"},
      {"bias_window", "--bias-window"},
      {"init_from_truth", "--init-from-truth"},
      {"columns", "--columns"},
      {"protocol", "--protocol"},
      {"time_base", "--time"},
      {"protocol_options", "--columns"},
      {"tracker.mode", "--mode"},
      {"imu_topic", "--topic"},
      {"truth_from_message", "--truth-from-message"},
      {"mag_topic", "--mag-topic"},
  };
  const auto it = flags.find(field);
  return std::string(it == flags.end() ? field : it->second);
}

// Runs the command as its arguments say; the options above only fill them in.
int run_replay_command(ReplayArguments& args) {
  ReplayOptions& opt = args.options;
  if (!args.bias.empty()) {
    opt.tracker.gyro_bias_rad_s =
        cli::parse_vector3("--bias", args.bias, "three numbers bx,by,bz in rad/s");
  }
  if (!args.bias_window.empty()) {
    opt.bias_window = cli::parse_time_window("--bias-window", args.bias_window);
  }
  if (!args.calibration.empty()) {
    const Calibration c = read_calibration_file(args.calibration);
    if (!corrects_a_sensor(c)) {
      throw cli::UsageError("--calibration: " + args.calibration +
                            " has no gyro, accel or mag section");
    }
    apply_calibration(c, opt.tracker);
  }
  // An ascii capture's line layout is its protocol's option; any other capture has no columns,
  // which validate() says.
  (opt.protocol == "ascii" ? opt.protocol_options.ascii_columns : opt.columns) = args.columns;
  if (!args.init.empty())
    opt.tracker.initial_orientation = cli::parse_quaternion("--init", args.init);
  opt.tracker.integrator =
      args.integrator == "second" ? IntegratorOrder::second : IntegratorOrder::first;
  opt.alignment = args.align == "none"    ? ScoreAlignment::none
                  : args.align == "first" ? ScoreAlignment::first_scored_row
                                          : ScoreAlignment::automatic;
  opt.time_base = *parse_time_base(args.time);  // CLI::IsMember checked the word
  cli::finish_tracking_options(args.tracking);
  if (!args.batch.paths.empty()) {
    if (!opt.log_path.empty()) throw cli::UsageError("--batch takes the logs or folders, not LOG");
    return run_batch_command(opt, args.batch);
  }
  if (opt.log_path.empty()) throw cli::UsageError("LOG is required (or --batch DIR...)");
  if (args.batch.jobs != 0 || !args.batch.table.empty()) {
    throw cli::UsageError("-j and --table go with --batch");
  }
  opt.format = args.format == "jsonl"  ? OrientationFormat::jsonl
               : args.format == "tum"  ? OrientationFormat::tum
               : args.format == "mcap" ? OrientationFormat::mcap
                                       : OrientationFormat::csv;
  ReplayReport report;
  {
    // On a terminal: the samples read, then --offline's smoothing, done of total.
    cli::TerminalProgress line("reading " + opt.log_path + ":", 0);
    const char* stage_shown = "reading";
    try {
      report = run_replay(opt, [&](const char* stage, std::uint64_t done, std::uint64_t total) {
        if (std::string_view(stage) != stage_shown) {
          stage_shown = stage;
          line.restart(std::string(stage) + ":", total);
        }
        line.update(done);
      });
    } catch (const OptionError& e) {
      throw cli::UsageError(e.spelled(replay_flag));
    }
  }
  cli::warn(report.cut_last_row);
  // The report goes where the orientation CSV does not.
  print_report(opt.output_path == "-" ? stderr : stdout, opt, report);
  // A run that integrated nothing has no answer: an error, after the report that shows why.
  if (const std::string why = why_nothing_integrated(opt, report); !why.empty()) {
    throw IoError::in_file(opt.log_path, "nothing integrated: " + why);
  }
  return 0;
}

}  // namespace

std::function<int()> add_replay_command(CLI::App& app) {
  auto args = std::make_shared<ReplayArguments>();
  ReplayOptions& o = args->options;
  CLI::App* cmd = app.add_subcommand(
      "replay", "Run the tracker over a recorded sample log (plain or .gz) as fast as possible");
  cmd->add_option("LOG", o.log_path,
                  "Sample log: t_s,gx,gy,gz[,ax,ay,az][,mx,my,mz]; - for stdin (not with --batch)");
  cmd->add_option("--batch", args->batch.paths,
                  "Replay every NAME.csv[.gz] in these folders (or these logs) that has "
                  "NAME_truth.csv[.gz] beside it (and NAME_movement_segments.csv, when there is "
                  "one), with the same options; print one table of scores, then their mean")
      ->expected(1, -1);
  cmd->add_option("-j,--jobs", args->batch.jobs,
                  "--batch: logs replayed at once (default: one per CPU it may use)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--table", args->batch.table,
                  "--batch: also write the table as CSV here (- for stdout)");
  cli::add_protocol_option(*cmd, o.protocol,
                           "LOG is a raw capture or binary dump of this protocol");
  cli::add_columns_option(*cmd, args->columns, true);
  cli::add_topic_options(*cmd, o.topics);
  cmd->add_option("--time", args->time,
                  "The log's time column: auto re-times it onto a fitted regular clock where it "
                  "is rounded, repeated or stamped in bursts after stalls (lost frames stay "
                  "gaps); regular re-times every row, jitter too; as-given uses it as it is (it "
                  "must then increase)")
      ->check(CLI::IsMember({"auto", "as-given", "regular"}))
      ->default_str("auto");
  cmd->add_option("-o,--output", o.output_path,
                  "Write the orientation CSV here (- for stdout): "
                  "t_s,qw,qx,qy,qz,wx,wy,wz,bx,by,bz,status");
  auto* bias = cmd->add_option("--bias", args->bias, "Gyro bias bx,by,bz in rad/s (default 0)");
  auto* window = cmd->add_option("--bias-window", args->bias_window,
                                 "Gyro bias = mean gyro over T0:T1 s of the log (a rest)")
                     ->excludes(bias);
  cmd->add_option("--calibration", args->calibration,
                  "Calibration file (imutrack calibrate): the gyro is corrected as "
                  "matrix · (raw − bias)")
      ->excludes(bias)
      ->excludes(window);
  cli::add_integrator_option(*cmd, args->integrator);
  auto* init = cmd->add_option("--init", args->init,
                               "Initial orientation w,x,y,z, body to world (default: from the "
                               "first accelerometer reading with yaw 0, else identity)");
  cmd->add_flag("--init-from-truth", o.init_from_truth,
                "Initial orientation = the first valid row of --truth")
      ->excludes(init);
  auto* truth = cmd->add_option("--truth", o.truth_path,
                                "Truth log t_s,qw,qx,qy,qz (nan allowed): print RMS error angles");
  cmd->add_flag("--truth-from-message", o.truth_from_message,
                "Score against the orientation a bag's or MCAP file's IMU messages carry (the "
                "device's own estimate) instead of a truth log")
      ->excludes(truth);
  cmd->add_option("--truth-output", o.truth_output_path,
                  "Also write the truth rows that were scored, in the output's --format and the "
                  "estimates' world frame (as the score aligned them): for evo");
  cmd->add_option("--segments", o.segments_path,
                  "Score only inside these segments (t_start_s,t_end_s per row)");
  cmd->add_option("--align", args->align,
                  "first: rotate the world frame onto the truth at the first scored row "
                  "(gyro-only and 6d heading is arbitrary); none: score as is; auto: none in 9d, "
                  "else first")
      ->check(CLI::IsMember({"first", "none", "auto"}))
      ->default_str("auto");
  cmd->add_flag(
      "--offline", o.offline,
      "Smooth forward and backward over the whole log (6d, 9d): most accurate, not causal");
  args->tracking.params = &o.tracker;
  cli::add_tracking_options(*cmd, args->tracking);
  cmd->add_option("--at", o.at_path,
                  "Write the orientation at these times (a CSV with a t_s column), by slerp "
                  "between estimates, instead of at every sample");
  cmd->add_option("--rate", o.rate_hz,
                  "Write the orientation on a regular grid at this rate, Hz (the multiples of "
                  "1/rate within the log), by slerp between estimates, instead of at every sample; "
                  "at most 10 times the log's own rate")
      ->check(cli::positive_number);
  cmd->add_option("--format", args->format,
                  "Output format: csv (the columns above), jsonl (one JSON object per line), tum "
                  "(t tx ty tz qx qy qz qw, space-separated, for evo), mcap (ROS 2 "
                  "QuaternionStamped and Imu messages at the log's UTC start plus t, for "
                  "Foxglove, PlotJuggler, ros2 bag)")
      ->check(CLI::IsMember({"csv", "jsonl", "tum", "mcap"}))
      ->default_str("csv");
  cmd->add_option("--svg", o.svg_path,
                  "Draw the run as SVG: with --truth the error (total, heading, inclination) "
                  "against time, else roll, pitch, yaw and the gyro bias; flags shaded");
  cmd->add_flag("--euler", o.euler,
                "Add roll_deg,pitch_deg,yaw_deg (Z-Y-X: q = Rz(yaw) Ry(pitch) Rx(roll)) to csv "
                "and jsonl output");

  return [args] { return run_replay_command(*args); };
}

}  // namespace imutrack
