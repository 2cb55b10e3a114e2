#include "decode_command.hpp"

#include <cstdio>
#include <memory>
#include <optional>

#include "cli_values.hpp"
#include "imutrack/bags/topic_sample_source.hpp"
#include "imutrack/drivers/timing/decoded_sample_source.hpp"
#include "imutrack/logs/option_error.hpp"
#include "imutrack/logs/output_paths.hpp"
#include "imutrack/logs/sample_log_writer.hpp"
#include "imutrack/logs/utc_time.hpp"
#include "imutrack/replay/replay.hpp"

namespace imutrack {

namespace {

struct DecodeArguments {
  ReplayOptions options;     ///< the capture and its protocol (log_path, protocol)
  std::string output = "-";  ///< sample log to write
};

// A bag's or MCAP file's IMU (and magnetometer) topic as a sample log: t_s from the first
// sample, the recording's start in the metadata.
int export_topics(const DecodeArguments& a) {
  std::unique_ptr<bags::TopicSampleSource> samples;
  try {
    samples = bags::open_topic_samples(a.options.log_path, a.options.topics);
  } catch (const OptionError& e) {
    throw cli::UsageError(e.spelled(cli::topic_flag));
  }
  const bags::ChosenTopics& topics = samples->topics();
  std::vector<std::pair<std::string, std::string>> metadata{
      {"source", a.options.log_path},
      {"topic", topics.imu.info.name},
      {"start", utc_iso8601_ns(samples->utc_start_ns().value_or(0))},
      {"time", samples->on_receive_times() ? "receive times" : "header stamps"}};
  if (topics.mag) metadata.emplace_back("mag_topic", topics.mag->info.name);
  std::optional<SampleLogWriter> writer;
  std::uint64_t written = 0;
  for (ImuSample s; samples->next(s); ++written) {
    if (!writer) {
      writer.emplace(a.output, SampleLogLayout{s.accel_m_s2.has_value(), topics.mag.has_value()},
                     metadata);
    }
    writer->write(s);
  }
  if (writer) writer->close();
  std::fprintf(stderr, "decoded %llu samples from %s: %s; %s\n",
               static_cast<unsigned long long>(written), a.options.log_path.c_str(),
               samples->columns_note().c_str(), samples->time_note().c_str());
  cli::warn(samples->cut_last_row());
  return written > 0 ? 0 : 1;
}

// Runs the command as its arguments say; the options above only fill them in.
int run_decode(DecodeArguments& a) {
  refuse_output_over_input("--output", a.output, {a.options.log_path});
  const bool topics = bags::sniff_log_format(a.options.log_path) != bags::LogFormat::csv;
  if (topics && a.options.protocol.empty()) return export_topics(a);
  if (a.options.protocol.empty()) {
    throw cli::UsageError("--protocol: required for " + a.options.log_path +
                          " (a raw capture or binary dump; a ROS 1 bag or MCAP file needs none)");
  }
  const std::unique_ptr<SampleSource> samples = open_samples(a.options);
  auto& decoded = static_cast<DecodedSampleSource&>(*samples);
  std::optional<SampleLogWriter> writer;
  ImuSample s;
  std::uint64_t written = 0;
  while (samples->next(s)) {
    if (!writer) {
      // The first sample tells which sensors the stream has.
      std::vector<std::pair<std::string, std::string>> metadata{{"source", a.options.log_path},
                                                                {"protocol", a.options.protocol}};
      // A field in no physical unit is said so: mx,my,mz are µT otherwise.
      if (decoded.mag_unit() != "uT") metadata.emplace_back("mag_unit", decoded.mag_unit());
      writer.emplace(a.output, SampleLogLayout{s.accel_m_s2.has_value(), s.mag_uT.has_value()},
                     metadata);
    }
    writer->write(s);
    ++written;
  }
  if (writer) writer->close();
  const DecoderCounters& c = decoded.decoder_counters();
  std::fprintf(stderr,
               "decoded %llu samples from %s: %llu frames, %llu checksum errors, %llu bytes "
               "skipped, %llu unknown messages, %llu truncated frames, %llu without a rate, %llu "
               "out of order, %llu device clock jumps re-based\n",
               static_cast<unsigned long long>(written), decoded.bytes().describe().c_str(),
               static_cast<unsigned long long>(c.frames),
               static_cast<unsigned long long>(c.checksum_errors),
               static_cast<unsigned long long>(c.bytes_skipped),
               static_cast<unsigned long long>(c.unknown_messages),
               static_cast<unsigned long long>(c.truncated_frames),
               static_cast<unsigned long long>(decoded.without_gyro()),
               static_cast<unsigned long long>(decoded.out_of_order()),
               static_cast<unsigned long long>(decoded.time_discontinuities()));
  return written > 0 ? 0 : 1;
}

}  // namespace

std::function<int()> add_decode_command(CLI::App& app) {
  auto a = std::make_shared<DecodeArguments>();
  ReplayOptions* options = &a->options;
  std::string* output = &a->output;
  CLI::App* cmd = app.add_subcommand(
      "decode",
      "Decode a raw capture or plain binary dump of a protocol, or a ROS 1 bag's or MCAP file's "
      "IMU topic, into a sample log");
  cmd->add_option("FILE", options->log_path,
                  "Raw capture (imutrack run --capture), binary dump, ROS 1 bag or MCAP file")
      ->required();
  cli::add_protocol_option(*cmd, options->protocol, "Protocol of FILE (not for a bag or MCAP)");
  cli::add_topic_options(*cmd, options->topics);
  cmd->add_option("--columns", options->protocol_options.ascii_columns,
                  "ascii line layout, e.g. t:ms,gx:dps,gy:dps,gz:dps (default: motioncal)");
  cmd->add_option("-o,--output", *output, "Sample log to write (- for stdout, the default)");

  return [a] { return run_decode(*a); };
}

}  // namespace imutrack
