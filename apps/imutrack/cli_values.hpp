// Values given on the command line as text ("bx,by,bz", "w,x,y,z", "T0:T1"), parsed with
// diagnostics that name the option and what it expects.
#pragma once

#include <CLI/CLI.hpp>
#include <Eigen/Geometry>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include "imutrack/bags/topic_sample_source.hpp"

#include "imutrack/logs/column_layout.hpp"
#include "imutrack/logs/sample_log_reader.hpp"
#include "imutrack/tracker/rest_bias.hpp"

namespace imutrack::cli {

/// A command line that cannot be carried out as given (exit status 2). The libraries throw
/// std::invalid_argument for options that contradict the data; main treats both alike.
class UsageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// "x,y,z", three finite numbers.
Eigen::Vector3d parse_vector3(std::string_view option, std::string_view text,
                              std::string_view expected);
/// "w,x,y,z", scalar first, of unit length within 1e-6 (then normalised).
Eigen::Quaterniond parse_quaternion(std::string_view option, std::string_view text);
/// "T0:T1" in seconds, T1 > T0.
TimeWindow parse_time_window(std::string_view option, std::string_view text);

/// The protocols the decoder registry knows, as prose: "xsens, mip, vectornav, witmotion or ascii".
std::string protocol_list();
/// Adds --protocol to cmd, checked by CLI11 against the registry's list (decoder_protocols()), so
/// that help, errors and the config file all spell the one list: `unknown protocol "sbus":
/// expected xsens, mip, vectornav, witmotion or ascii`.
CLI::Option* add_protocol_option(CLI::App& cmd, std::string& protocol, const std::string& help);

/// Adds --columns to cmd: the sample log's columns in order with their units (column_layout.hpp),
/// and with ascii_too, the ascii protocol's line layout as well.
CLI::Option* add_columns_option(CLI::App& cmd, std::string& columns, bool ascii_too);

/// The --columns text as a layout (nullopt when empty); UsageError naming --columns if bad.
std::optional<ColumnLayout> parse_columns_option(const std::string& text);
/// Every sample of log, its columns read by the --columns text (empty: by name), for the commands
/// that need the whole log. Says on standard error how the columns were read (when not by their
/// standard names) and warns of a cut last row.
/// A bag's or MCAP file's topics: topics as --topic and --mag-topic say.
SampleLog read_log_with_columns(const std::string& log, const std::string& columns,
                                const bags::TopicSelection& topics = {});

/// Adds --topic and --mag-topic to cmd: which topics of a ROS 1 bag or MCAP file to read.
void add_topic_options(CLI::App& cmd, bags::TopicSelection& topics);
/// The flag an OptionError of the topics names: imu_topic is --topic, mag_topic --mag-topic.
std::string topic_flag(std::string_view field);

/// "LOG: columns read as: NOTE" on standard error, if note is not empty (how a log's columns
/// were read when not by their standard names).
void say_columns(const std::string& log, const std::string& note);

/// "warning: note" on standard error, if note is not empty (e.g. a log's cut last row).
void warn(std::string_view note);

}  // namespace imutrack::cli
