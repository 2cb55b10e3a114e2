// The one check of ReplayOptions before anything is read or written: options that contradict each
// other, and outputs that would destroy an input. Each refusal names the fields (OptionError).
#include <cmath>

#include "imutrack/bags/topic_log.hpp"
#include "imutrack/logs/option_error.hpp"
#include "imutrack/logs/output_paths.hpp"
#include "imutrack/replay/replay.hpp"
#include "imutrack/tracker/tracker_params_check.hpp"

namespace imutrack {

namespace {

void check_outputs(const ReplayOptions& o) {
  for (const auto& [field, path] :
       {std::pair{"output_path", &o.output_path}, std::pair{"svg_path", &o.svg_path},
        std::pair{"truth_output_path", &o.truth_output_path}}) {
    refuse_output_over_input(field, *path, {o.log_path, o.truth_path, o.segments_path, o.at_path});
  }
  if (!o.svg_path.empty() && o.svg_path == o.output_path)
    throw OptionError("svg_path", "{svg_path} and {output_path} name the same file: " + o.svg_path);
  const std::string& truth_out = o.truth_output_path;
  if (truth_out.empty()) return;
  if (o.truth_path.empty() && !o.truth_from_message) {
    throw OptionError("truth_output_path",
                      "needs {truth_path} or {truth_from_message}: there is no truth to write");
  }
  if (truth_out == o.output_path || truth_out == o.svg_path) {
    throw OptionError("truth_output_path",
                      std::string("names the same file as {") +
                          (truth_out == o.output_path ? "output_path" : "svg_path") +
                          "}: " + truth_out);
  }
}

// What shapes the orientation output needs one.
void check_output_shape(const ReplayOptions& o) {
  if (o.euler && o.format == OrientationFormat::tum)
    throw OptionError("euler", "the tum format has no room for Euler angles (csv or jsonl)");
  if (o.euler && o.format == OrientationFormat::mcap)
    throw OptionError("euler", "an MCAP file holds quaternions: Euler angles are csv's or jsonl's");
  if (o.format == OrientationFormat::mcap && !o.truth_output_path.empty()) {
    throw OptionError("truth_output_path",
                      "is written as csv, jsonl or tum, not mcap: give {format} one of those");
  }
  if ((o.rate_hz > 0 || o.euler) && o.output_path.empty())
    throw OptionError(o.rate_hz > 0 ? "rate_hz" : "euler",
                      "shapes the output: give {output_path} (a file, or - for standard output)");
  if (o.format != OrientationFormat::csv && o.output_path.empty() && o.truth_output_path.empty())
    throw OptionError("format", "shapes the outputs: give {output_path} or {truth_output_path}");
  if (!o.at_path.empty() && o.output_path.empty())
    throw OptionError("at_path", "needs {output_path} (a file, or - for standard output)");
  if (!(o.rate_hz >= 0) || !std::isfinite(o.rate_hz))
    throw OptionError("rate_hz", "expected a rate above 0 Hz");
  if (o.rate_hz > 0 && !o.at_path.empty())
    throw OptionError("rate_hz", "{rate_hz} and {at_path}: give one or the other");
}

}  // namespace

void validate(const ReplayOptions& o) {
  if (o.log_path.empty()) throw OptionError("log_path", "a sample log is needed");
  check_outputs(o);
  check_output_shape(o);
  if (o.bias_window && o.log_path == "-")
    throw OptionError("bias_window", "reads the log twice and cannot be used with standard input");
  const bool has_truth = !o.truth_path.empty() || o.truth_from_message;
  if (o.init_from_truth && !has_truth)
    throw OptionError("init_from_truth", "needs {truth_path} or {truth_from_message}");
  if (!o.segments_path.empty() && !has_truth)
    throw OptionError("segments_path", "needs {truth_path} or {truth_from_message}");
  if (o.truth_from_message && !o.truth_path.empty())
    throw OptionError("truth_from_message", "{truth_path} and {truth_from_message}: give one");
  if (o.truth_from_message &&
      (!o.protocol.empty() || bags::sniff_log_format(o.log_path) == bags::LogFormat::csv)) {
    throw OptionError("truth_from_message",
                      "needs a ROS 1 bag or MCAP file: " + o.log_path + " has no IMU messages");
  }
  if (!o.columns.empty() && !o.protocol.empty())
    throw OptionError("columns", "a " + o.protocol +
                                     " capture has no columns (columns are for sample logs; for "
                                     "the ascii protocol, the layout is its protocol option)");
  if (o.time_base != TimeBase::automatic && !o.protocol.empty())
    throw OptionError("time_base", "is for a sample log's time column: a " + o.protocol +
                                       " capture is timed by its decoder");
  validate(o.tracker);
}

}  // namespace imutrack
