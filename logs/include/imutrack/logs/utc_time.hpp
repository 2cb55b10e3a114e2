// The current UTC time as ISO 8601 ("2026-12-12T09:23:52Z"), for the metadata of recordings,
// captures and calibration files.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace imutrack {

std::string utc_now_iso8601();

/// A time in ns since 1970 as ISO 8601 UTC with nine decimals ("2023-11-14T22:13:20.010000000Z"):
/// the start of a recording whose messages are stamped so.
std::string utc_iso8601_ns(std::int64_t ns_since_1970);

/// "YYYY-MM-DDTHH:MM:SS[.fraction]Z" as ns since 1970; nullopt for anything else.
std::optional<std::int64_t> parse_utc_iso8601_ns(std::string_view text);

}  // namespace imutrack
