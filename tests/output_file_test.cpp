// The two ways imutrack writes a file (OutputFile): a command's output replaces its path only
// once complete; a recording never opens an existing file; and neither ever ends in a cut row.
#include "imutrack/logs/output_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "imutrack/logs/csv_file_writer.hpp"
#include "imutrack/logs/csv_table_reader.hpp"
#include "imutrack/logs/io_error.hpp"
#include "support/temp_dir.hpp"

namespace imutrack {
namespace {

std::size_t files_in(const testing::TempDir& dir) {
  std::size_t n = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir.path())) ++n;
  return n;
}

TEST(OutputFile, AReplaceOutputReachesItsPathOnlyWhenCommitted) {
  testing::TempDir dir;
  const std::string path = dir.write("out.csv", "old\n");
  ::chmod(path.c_str(), 0640);
  {
    OutputFile out(path, OutputMode::replace);
    out.write_all("new, never committed\n");
    EXPECT_EQ(testing::read_file(path), "old\n");  // meanwhile in a temporary beside it
    EXPECT_EQ(files_in(dir), 2u);
  }
  EXPECT_EQ(testing::read_file(path), "old\n");
  EXPECT_EQ(files_in(dir), 1u);  // the temporary is gone
  OutputFile out(path, OutputMode::replace);
  out.write_all("new\n");
  out.commit();
  EXPECT_EQ(testing::read_file(path), "new\n");
  EXPECT_EQ(files_in(dir), 1u);
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0640u);  // the replaced file's mode, not mkstemp's 0600
}

TEST(OutputFile, AFifoOrDeviceIsWrittenToNotReplaced) {
  // -o /dev/null once renamed a temporary over /dev/null (a regular file in its place). A FIFO
  // stands for every path that is not a regular file: written to as it is, and still a FIFO.
  testing::TempDir dir;
  const std::string fifo = dir.file("pipe");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const pid_t reader = ::fork();
  if (reader == 0) {  // the reader: copies what arrives into a file, then exits
    FILE* in = std::fopen(fifo.c_str(), "r");
    FILE* out = std::fopen((fifo + ".read").c_str(), "w");
    for (int c; in && out && (c = std::fgetc(in)) != EOF;) std::fputc(c, out);
    std::_Exit(in && out && std::fclose(out) == 0 ? 0 : 1);
  }
  {
    OutputFile out(fifo, OutputMode::replace);
    EXPECT_TRUE(out.writes_through());
    out.write_all("rows\n");
    out.commit();
  }
  int status = 0;
  ASSERT_EQ(::waitpid(reader, &status, 0), reader);
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_EQ(testing::read_file(fifo + ".read"), "rows\n");
  struct stat st {};
  ASSERT_EQ(::stat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  EXPECT_EQ(files_in(dir), 2u);  // no temporary left beside it
  try {
    OutputFile folder(dir.path().string(), OutputMode::replace);
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("is a folder"), std::string::npos) << e.what();
  }
}

TEST(OutputFile, ARecordingTakesTheNextFreeNameAndNeverTruncates) {
  testing::TempDir dir;
  const std::string path = dir.write("imu.csv", "recorded before the restart\n");
  dir.write("imu.1.csv", "and before the one before\n");
  {
    OutputFile out(path, OutputMode::new_file);
    EXPECT_EQ(out.path(), dir.file("imu.2.csv"));
    out.write_all("after\n");
  }  // a recording keeps what was written, commit() or not
  EXPECT_EQ(testing::read_file(path), "recorded before the restart\n");
  EXPECT_EQ(testing::read_file(dir.file("imu.1.csv")), "and before the one before\n");
  EXPECT_EQ(testing::read_file(dir.file("imu.2.csv")), "after\n");
  EXPECT_EQ(numbered_path("a.b/raw", 3), "a.b/raw.3");
  EXPECT_EQ(numbered_path("/x/.hidden", 1), "/x/.hidden.1");
  EXPECT_EQ(numbered_path("cap.imucap", 1), "cap.1.imucap");
}

TEST(OutputFile, AnUnwritableFolderIsReportedWithThePath) {
  testing::TempDir dir;
  const std::string path = dir.file("absent/out.csv");
  for (const OutputMode mode : {OutputMode::replace, OutputMode::new_file}) {
    try {
      OutputFile out(path, mode);
      FAIL() << "opened " << path;
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find(path + ": cannot "), std::string::npos) << e.what();
    }
  }
}

// A writer killed at any moment loses no row it flushed and never has a cut row read as data.
// The writer hands the kernel whole rows only (write(2) of its buffer, never stdio's, which
// spills when full wherever that is). Linux can still stop a write(2) between two pages of the
// file when a fatal signal arrives, so a kill -9 that lands inside one (microseconds a second at
// a recording's rate; here, writing flat out, it does happen) leaves a last row without its
// newline: the reader reports that row and stops before it.
TEST(OutputFile, AWriterKilledMidStreamLeavesNoCutRowThatReadsAsData) {
  testing::TempDir dir;
  for (int run = 0; run < 5; ++run) {
    const std::string path = dir.file("rows" + std::to_string(run) + ".csv");
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      CsvFileWriter out(path, OutputMode::new_file);
      out.write_line("k,value,pad");
      // Rows of uneven length, so the 64 KiB buffer never ends on a row boundary by chance.
      for (long k = 0;; ++k) {
        out.write_line(std::to_string(k) + ",-41.05424880981445," +
                       std::string(static_cast<std::size_t>(k % 7 + 1), '1'));
      }
    }
    ::usleep(30000 + 7000 * run);
    ::kill(child, SIGKILL);
    int status = 0;
    ::waitpid(child, &status, 0);
    CsvTableReader table(path, "k,value,pad");
    std::vector<double> row(3);
    double k = 0;
    while (table.next_row(row)) {
      ASSERT_EQ(row[0], k) << "run " << run;
      ASSERT_EQ(row[1], -41.05424880981445) << "run " << run << ", row " << k;
      ++k;
    }
    EXPECT_GT(k, 1000) << "run " << run;
    const std::string text = testing::read_file(path);
    EXPECT_EQ(text.back() != '\n', !table.cut_last_row().empty()) << "run " << run;
  }
}

}  // namespace
}  // namespace imutrack
