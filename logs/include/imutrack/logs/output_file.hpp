// A file being written, opened in one of the two ways imutrack writes files, so that no run,
// failed or killed, destroys what a user had:
//
// - replace: a command's output (replay -o, decode -o, calibrate -o, allan's files). The bytes go
//   to a temporary file in the same folder, renamed over the path by commit() once complete. A
//   run that fails before commit() leaves the path as it was (absent, or the previous file), and
//   never a half file: the temporary is removed. A signal that ends the process removes it too,
//   when the program's handler calls remove_output_temporaries() (imutrack's does, for SIGINT and
//   SIGTERM). (A kill -9 leaves the temporary, named .NAME.tmp-XXXXXX, beside it; the path is
//   still untouched.)
// - new_file: a recording (run --record, --capture, capture -o). Rows must reach the disk as they
//   come, so there is no temporary; instead an existing file is never opened: if the path is
//   taken, the first free name of STEM.1.EXT, STEM.2.EXT, ... is used, so a restart or a SIGHUP
//   without rotation keeps every row recorded before it.
//
// "-" is standard output, written through as it comes (neither mode applies).
//
// Writes go straight to the descriptor with write(2), never through stdio's buffer, so what the
// caller hands over in one write_all() (whole rows) reaches the kernel whole: a process killed
// at any moment leaves a file that ends at a row boundary.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace imutrack {

enum class OutputMode { replace, new_file };

class OutputFile {
 public:
  /// Opens path as the mode says. Throws IoError naming the path if it cannot.
  OutputFile(std::string path, OutputMode mode);
  /// Without commit(): a replace output is abandoned (its temporary removed); a new_file output
  /// is closed, keeping everything written.
  ~OutputFile();
  OutputFile(OutputFile&& other) noexcept;
  OutputFile& operator=(OutputFile&&) = delete;
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  /// Writes all of data, retrying short writes. Throws IoError naming the path on failure.
  void write_all(std::string_view data);
  /// Closes the file; a replace output is renamed into place. Throws IoError on failure.
  void commit();

  /// The path the data ends up at: the one asked for, or (new_file) the free name chosen.
  const std::string& path() const { return path_; }
  bool is_stdout() const { return path_ == "-"; }
  /// True for a recording or standard output: bytes land at path() as they are written.
  bool writes_through() const { return temporary_.empty(); }

 private:
  std::string path_;
  std::string temporary_;  ///< replace mode: where the bytes go until commit()
  int fd_ = -1;
  int tracked_ = -1;  ///< its slot among the temporaries remove_output_temporaries() knows
};

/// Removes every replace output's temporary file that is open now. Async-signal-safe: for a
/// handler of SIGINT or SIGTERM, before the process ends. The first 64 open at once are known.
void remove_output_temporaries() noexcept;

/// Writes text to path in replace mode (temporary, then rename). Throws IoError.
void write_file_replacing(const std::string& path, std::string_view text);

/// The name new_file mode tries for attempt n ≥ 1: "a/imu.csv" → "a/imu.1.csv", "raw" → "raw.1".
std::string numbered_path(const std::string& path, int n);

}  // namespace imutrack
