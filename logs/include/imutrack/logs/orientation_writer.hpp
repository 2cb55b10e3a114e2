// Writes orientation estimates, one line per estimate, in the format the next tool reads:
//   csv    t_s,qw,qx,qy,qz,wx,wy,wz,bx,by,bz,status
//          time in seconds, q body → world scalar first, bias-corrected body rate and bias in
//          rad/s, all with 9 decimals (1 ns, 2e-9 rad); status is the decimal value of the
//          StatusFlag bits. pandas, PlotJuggler and spreadsheets read it as it is.
//   jsonl  one JSON object per line with the same fields:
//          {"t_s":1.5,"q":[w,x,y,z],"omega_rad_s":[x,y,z],"bias_rad_s":[x,y,z],"status":0}
//   tum    the TUM RGB-D trajectory format that evo reads (`evo_traj tum FILE`):
//          "t_s tx ty tz qx qy qz qw", space-separated, the time with fixed microseconds,
//          position 0 (an IMU has none) and the quaternion SCALAR LAST, as that format defines
//          it: the one format imutrack writes so. (truth_writer.hpp writes the truth beside it.)
// With euler, csv and jsonl also carry roll, pitch and yaw in degrees (Z-Y-X, euler_angles.hpp:
// q = Rz(yaw) ⊗ Ry(pitch) ⊗ Rx(roll)), for plots; the quaternion stays the state.
#pragma once

#include <string>
#include <string_view>

#include "imutrack/logs/csv_file_writer.hpp"
#include "imutrack/tracker/estimate.hpp"

namespace imutrack {

/// mcap is not a line format: bags/mcap_estimate_writer.hpp writes it, and OrientationWriter
/// refuses it.
enum class OrientationFormat { csv, jsonl, tum, mcap };

/// "csv", "jsonl", "tum", "mcap".
const char* orientation_format_name(OrientationFormat format);

class OrientationWriter {
 public:
  static constexpr const char* kCsvHeader = "t_s,qw,qx,qy,qz,wx,wy,wz,bx,by,bz,status";

  /// Opens path ("-" for standard output) and writes the header the format has (csv: the column
  /// names; tum: a "#" line naming them; jsonl: none).
  explicit OrientationWriter(std::string path, OrientationFormat format = OrientationFormat::csv,
                             bool euler = false);
  void write(const Estimate& e);
  void close() { out_.close(); }
  void flush() { out_.flush(); }

 private:
  CsvFileWriter out_;
  OrientationFormat format_;
  bool euler_;
};

}  // namespace imutrack
