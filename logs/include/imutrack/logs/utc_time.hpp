// The current UTC time as ISO 8601 ("2026-12-12T09:23:52Z"), for the metadata of recordings,
// captures and calibration files.
#pragma once

#include <string>

namespace imutrack {

std::string utc_now_iso8601();

}  // namespace imutrack
