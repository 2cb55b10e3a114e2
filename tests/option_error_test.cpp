// Libraries name the fields of their options; the command line and Python spell them their way.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "imutrack/logs/option_error.hpp"
#include "imutrack/replay/replay.hpp"

namespace imutrack {
namespace {

std::string as_flags(std::string_view field) {
  static const std::map<std::string_view, std::string> flags{
      {"truth_output_path", "--truth-output"}, {"truth_path", "--truth"}};
  const auto it = flags.find(field);
  return it == flags.end() ? std::string(field) : it->second;
}

TEST(OptionError, NamesItsFieldsAndIsSpelledByWhoeverFilledTheOptions) {
  const OptionError e("truth_output_path", "needs {truth_path}: there is no truth to write");
  EXPECT_EQ(e.field(), "truth_output_path");
  EXPECT_STREQ(e.what(), "truth_output_path: needs truth_path: there is no truth to write");
  EXPECT_EQ(e.spelled(as_flags), "--truth-output: needs --truth: there is no truth to write");
  // Braces around what is no field's name (a path, a JSON value) are left as they are.
  const OptionError quoted("truth_path", "{\"a\": 1} and /data/{Run 1}/x.csv");
  EXPECT_EQ(quoted.spelled(as_flags), "--truth: {\"a\": 1} and /data/{Run 1}/x.csv");
}

std::string refusal(const ReplayOptions& o) {
  try {
    validate(o);
  } catch (const OptionError& e) {
    return e.field() + " | " + e.problem();
  }
  return "accepted";
}

TEST(ReplayOptionsCheck, EachContradictionIsRefusedByTheFieldsItInvolves) {
  ReplayOptions o;
  o.log_path = "log.csv";
  EXPECT_EQ(refusal(o), "accepted");
  o.segments_path = "segments.csv";
  EXPECT_EQ(refusal(o), "segments_path | needs {truth_path} or {truth_from_message}");
  o = {};
  o.log_path = "log.csv";
  o.at_path = "times.csv";
  EXPECT_EQ(refusal(o), "at_path | needs {output_path} (a file, or - for standard output)");
  o.output_path = "out.csv";
  o.rate_hz = 50;
  EXPECT_EQ(refusal(o), "rate_hz | {rate_hz} and {at_path}: give one or the other");
  o = {};
  o.log_path = "log.csv";
  o.output_path = o.svg_path = "same";
  EXPECT_EQ(refusal(o), "svg_path | {svg_path} and {output_path} name the same file: same");
  o = {};
  o.log_path = "log.csv";
  o.euler = true;
  o.output_path = "out.tum";
  o.format = OrientationFormat::tum;
  EXPECT_EQ(refusal(o).substr(0, 8), "euler | ");
  o = {};
  o.log_path = "-";
  o.bias_window = TimeWindow{0, 1};
  EXPECT_EQ(refusal(o).substr(0, 14), "bias_window | ");
  o = {};
  o.log_path = "capture.bin";
  o.protocol = "xsens";
  o.columns = "t:s,gx,gy,gz";
  EXPECT_EQ(refusal(o).substr(0, 10), "columns | ");
}

}  // namespace
}  // namespace imutrack
