// Files the executable reads at run time (the demo's recording): installed under
// PREFIX/share/imutrack/ and found there, beside the executable's PREFIX/bin/; from a build tree,
// in the source tree the build came from.
#pragma once

#include <string>

namespace imutrack::cli {

/// The path of `relative` (e.g. "recordings/xio_fusion/sensor_data.csv.gz"): under
/// ../share/imutrack/ from the running executable when it is there, else under the source tree.
std::string share_data_path(const std::string& relative);

}  // namespace imutrack::cli
