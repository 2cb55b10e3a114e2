// Writes orientation estimates as CSV:
//   t_s,qw,qx,qy,qz,wx,wy,wz,bx,by,bz,status
// time in seconds, q body → world scalar first, bias-corrected body rate and bias in rad/s, all
// with 9 decimals (1 ns, 2e-9 rad); status is the decimal value of the StatusFlag bits.
#pragma once

#include <string>

#include "imutrack/logs/csv_file_writer.hpp"
#include "imutrack/tracker/estimate.hpp"

namespace imutrack {

class OrientationCsvWriter {
 public:
  static constexpr const char* kHeader = "t_s,qw,qx,qy,qz,wx,wy,wz,bx,by,bz,status";

  /// Opens path ("-" for standard output) and writes the header.
  explicit OrientationCsvWriter(std::string path);
  void write(const Estimate& e);
  void close() { out_.close(); }
  void flush() { out_.flush(); }

 private:
  CsvFileWriter out_;
};

}  // namespace imutrack
