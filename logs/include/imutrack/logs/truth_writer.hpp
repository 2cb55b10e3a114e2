// Writes truth rows (a time and an orientation, body to world) in each format replay's
// orientation output has, so the truth goes to the next tool beside the estimates:
//   csv    t_s,qw,qx,qy,qz, the truth log's own format (truth_log_reader.hpp reads it back)
//   jsonl  {"t_s":1.5,"q":[w,x,y,z]}
//   tum    "t tx ty tz qx qy qz qw", as the orientation output writes it (scalar last)
#pragma once

#include <Eigen/Geometry>
#include <string>

#include "imutrack/logs/csv_file_writer.hpp"
#include "imutrack/logs/orientation_writer.hpp"

namespace imutrack {

class TruthWriter {
 public:
  static constexpr const char* kCsvHeader = "t_s,qw,qx,qy,qz";

  /// Opens path ("-" for standard output; a file is replaced when closed) and writes the
  /// format's header. Throws IoError.
  TruthWriter(std::string path, OrientationFormat format);
  void write(double t_s, const Eigen::Quaterniond& q);
  /// Renames the finished file into place. Without it, the path keeps what it had.
  void close() { out_.close(); }

 private:
  CsvFileWriter out_;
  OrientationFormat format_;
};

}  // namespace imutrack
