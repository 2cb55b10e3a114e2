// Writes a sample log (the format SampleLogReader reads): "# key: value" metadata lines, the header
// t_s,gx,gy,gz[,ax,ay,az][,mx,my,mz] and one row per sample, every number in its shortest form that
// reads back exactly, so a log written and read again gives the same samples bit for bit.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "imutrack/logs/csv_file_writer.hpp"
#include "imutrack/logs/output_file.hpp"
#include "imutrack/tracker/imu_sample.hpp"

namespace imutrack {

struct SampleLogLayout {
  bool accel = false;  ///< write ax,ay,az
  bool mag = false;    ///< write mx,my,mz
};

class SampleLogWriter {
 public:
  /// Opens path ("-" for standard output) as an output that replaces path when closed (see
  /// OutputFile), and writes the metadata and the header. Metadata keys and values must be
  /// single lines; keys must not contain ':'.
  SampleLogWriter(std::string path, SampleLogLayout layout,
                  const std::vector<std::pair<std::string, std::string>>& metadata = {});
  /// The same into a file already open (a recording, opened before its columns were known).
  SampleLogWriter(OutputFile file, SampleLogLayout layout,
                  const std::vector<std::pair<std::string, std::string>>& metadata = {});

  /// Writes one row. A sample without accel (or mag) in a layout that has it is written as nan.
  void write(const ImuSample& sample);
  void flush() { out_.flush(); }
  void close() { out_.close(); }
  const std::string& path() const { return out_.path(); }

 private:
  CsvFileWriter out_;
  SampleLogLayout layout_;
};

}  // namespace imutrack
