// The current UTC time as ISO 8601 ("2026-12-12T09:23:52Z"), for the metadata of recordings,
// captures and calibration files.
#pragma once

#include <cstdint>
#include <string>

namespace imutrack {

std::string utc_now_iso8601();

/// A time in ns since 1970 as ISO 8601 UTC with nine decimals ("2023-11-14T22:13:20.010000000Z"):
/// the start of a recording whose messages are stamped so.
std::string utc_iso8601_ns(std::int64_t ns_since_1970);

}  // namespace imutrack
