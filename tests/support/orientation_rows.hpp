// The rows of an orientation CSV (t_s,qw,qx,qy,qz,wx,wy,wz,bx,by,bz,status), for tests that
// compare a replay's output with a closed form or with another replay.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace imutrack::testing {

struct OrientationRow {
  double t_s = 0;
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  unsigned status = 0;
};

/// Every row of the orientation CSV at path. Throws IoError as CsvTableReader does, and
/// std::runtime_error when the file does not have the twelve columns.
std::vector<OrientationRow> read_orientation(const std::string& path);

}  // namespace imutrack::testing
