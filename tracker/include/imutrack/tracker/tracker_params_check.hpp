// The one check of the tracker's parameters, whatever set them: the command line, a config file,
// a calibration file, Python. A value the tracker cannot use is refused with the field's name,
// never taken to turn every estimate into NaN. The numbers are checked against the ranges of
// the parameter table (tracker_param_table.hpp), the vectors and matrices here.
#pragma once

#include "imutrack/tracker/tracker_params.hpp"

namespace imutrack {

/// Throws std::invalid_argument naming the first field the tracker cannot use ("max_gap_s:
/// expected a finite number above 0 s, got -1"; drift numbers as "drift.tau_accel_s: ...").
/// The Tracker's constructor calls it.
void validate(const DriftCorrectionParams& params);
void validate(const TrackerParams& params);

}  // namespace imutrack
