#include "decode_command.hpp"

#include <cstdio>
#include <memory>
#include <optional>

#include "imutrack/drivers/decoded_sample_source.hpp"
#include "imutrack/drivers/sample_log_writer.hpp"
#include "output_paths.hpp"
#include "replay.hpp"

namespace imutrack {

std::function<int()> add_decode_command(CLI::App& app) {
  auto options = std::make_shared<ReplayOptions>();
  auto output = std::make_shared<std::string>("-");
  CLI::App* cmd = app.add_subcommand(
      "decode", "Decode a raw capture or plain binary dump of a protocol into a sample log");
  cmd->add_option("FILE", options->log_path, "Raw capture (imutrack run --capture) or binary dump")
      ->required();
  cmd->add_option("--protocol", options->protocol, "xsens, mip, vectornav, witmotion or ascii")
      ->required();
  cmd->add_option("--columns", options->protocol_options.ascii_columns,
                  "ascii line layout, e.g. t:ms,gx:dps,gy:dps,gz:dps (default: motioncal)");
  cmd->add_option("-o,--output", *output, "Sample log to write (- for stdout, the default)");

  return [options, output]() {
    cli::refuse_output_over_input("--output", *output, {options->log_path});
    const std::unique_ptr<SampleSource> samples = open_samples(*options);
    auto& decoded = static_cast<DecodedSampleSource&>(*samples);
    std::optional<SampleLogWriter> writer;
    ImuSample s;
    std::uint64_t written = 0;
    while (samples->next(s)) {
      if (!writer) {
        // The first sample tells which sensors the stream has.
        std::vector<std::pair<std::string, std::string>> metadata{{"source", options->log_path},
                                                                  {"protocol", options->protocol}};
        // A field in no physical unit is said so: mx,my,mz are µT otherwise.
        if (decoded.mag_unit() != "uT") metadata.emplace_back("mag_unit", decoded.mag_unit());
        writer.emplace(*output, SampleLogLayout{s.accel_m_s2.has_value(), s.mag_uT.has_value()},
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
                 "out of order\n",
                 static_cast<unsigned long long>(written), decoded.bytes().describe().c_str(),
                 static_cast<unsigned long long>(c.frames),
                 static_cast<unsigned long long>(c.checksum_errors),
                 static_cast<unsigned long long>(c.bytes_skipped),
                 static_cast<unsigned long long>(c.unknown_messages),
                 static_cast<unsigned long long>(c.truncated_frames),
                 static_cast<unsigned long long>(decoded.without_gyro()),
                 static_cast<unsigned long long>(decoded.out_of_order()));
    return written > 0 ? 0 : 1;
  };
}

}  // namespace imutrack
