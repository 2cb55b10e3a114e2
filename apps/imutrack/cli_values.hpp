// Values given on the command line as text ("bx,by,bz", "w,x,y,z", "T0:T1"), parsed with
// diagnostics that name the option and what it expects.
#pragma once

#include <Eigen/Geometry>
#include <stdexcept>
#include <string>
#include <string_view>

#include "imutrack/calibration/rest_bias.hpp"

namespace imutrack::cli {

/// A command line that cannot be carried out as given (exit status 2).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// "x,y,z", three finite numbers.
Eigen::Vector3d parse_vector3(std::string_view option, std::string_view text,
                              std::string_view expected);
/// "w,x,y,z", scalar first, of unit length within 1e-6 (then normalised).
Eigen::Quaterniond parse_quaternion(std::string_view option, std::string_view text);
/// "T0:T1" in seconds, T1 > T0.
TimeWindow parse_time_window(std::string_view option, std::string_view text);

/// "warning: note" on standard error, if note is not empty (e.g. a log's cut last row).
void warn(std::string_view note);

}  // namespace imutrack::cli
