// No command may write over a file it reads: the same path, another spelling of it, a symbolic
// link to it. Each is refused before anything is opened, with one line and exit status 2, and the
// input is left as it was.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

namespace imutrack {
namespace {

std::string rest_log() {
  std::string text = "t_s,gx,gy,gz,ax,ay,az\n";
  for (int k = 0; k < 3000; ++k) text += std::to_string(k * 0.01) + ",0.001,0,0,0,0,9.81\n";
  return text;
}

TEST(OutputSafety, NoCommandWritesOverItsInput) {
  testing::TempDir dir;
  const std::string text = rest_log();
  const std::string log = dir.write("log.csv", text);
  const std::string link = dir.file("link.csv");
  std::filesystem::create_symlink(log, link);
  const std::string respelled = dir.file(".") + "/log.csv";
  for (const std::string& output : {log, link, respelled}) {
    for (const std::string& command :
         {"replay " + log + " -o " + output, "calibrate bias " + log + " -o " + output,
          "calibrate multipos " + log + " -o " + output, "allan " + log + " -o " + output,
          "allan " + log + " --svg " + output, "allan " + log + " --kalibr " + output,
          "decode " + log + " --protocol ascii -o " + output}) {
      const auto r = testing::run_imutrack(command);
      EXPECT_EQ(r.exit_code, 2) << command << "\n" << r.err;
      EXPECT_NE(r.err.find(output + " is the input " + log), std::string::npos) << r.err;
      EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;  // one line
      ASSERT_EQ(testing::read_file(log), text) << command;
    }
  }
}

TEST(OutputSafety, ADifferentOutputIsWritten) {
  testing::TempDir dir;
  const std::string log = dir.write("log.csv", rest_log());
  const auto r = testing::run_imutrack("replay " + log + " -o " + dir.file("out.csv"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir.file("out.csv")));
}

}  // namespace
}  // namespace imutrack
