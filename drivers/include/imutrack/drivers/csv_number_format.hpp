// Number formatting for the CSV writers. Logs are written in the C locale whatever the user's is.
#pragma once

#include <string>

namespace imutrack {

/// Appends x with exactly `decimals` digits after the point (at most 9), e.g. -0.012345679.
/// Finite values beyond ±9e9 and non-finite ones fall back to the shortest exact form ("nan",
/// "inf", "-inf", "1.5e+12"). Returns one past the last character written; needs 32 bytes.
char* append_fixed(char* out, double x, int decimals);

/// Appends the shortest text that reads back as exactly x (needs 32 bytes).
char* append_shortest(char* out, double x);

/// x in its shortest exact form, for diagnostics.
std::string format_shortest(double x);

}  // namespace imutrack
