// Numbers in imutrack's CSV files: parsed and formatted in the C locale whatever the user's is, and
// fast, because a replay is mostly parsing and formatting.
#pragma once

#include <string>
#include <string_view>

namespace imutrack {

/// Parses a whole field as a decimal number (optional sign, digits, point, exponent; "nan",
/// "inf"). Gives exactly std::from_chars's correctly rounded result; false if the field is not a
/// number or has anything around it.
bool parse_number(std::string_view field, double& value);

/// The quick part of parse_number, on the text from p on: a plain decimal (optional sign, digits,
/// point, exponent) of at most 19 digits that one IEEE operation converts exactly. Sets value
/// (parse_number's result for that text) and returns one past its last character; nullptr when
/// the text does not start so (then only parse_number can tell). For a reader that scans each
/// row once.
const char* parse_plain_number(const char* p, const char* end, double& value);

/// Appends x with exactly `decimals` digits after the point (at most 9), e.g. -0.012345679.
/// Finite values beyond ±9e9 and non-finite ones fall back to the shortest exact form ("nan",
/// "inf", "-inf", "1.5e+12"). Returns one past the last character written; needs 32 bytes.
char* append_fixed(char* out, double x, int decimals);
/// The same with the count of decimals (0 to 9) fixed where it is called: the orientation
/// file's nine, say, on its per-row path.
template <int Decimals>
char* append_fixed(char* out, double x);

/// Appends text as it is. Returns one past the last character written.
char* append_text(char* out, std::string_view text);

/// Appends the shortest text that reads back as exactly x (needs 32 bytes).
char* append_shortest(char* out, double x);

/// x in its shortest exact form, for diagnostics.
std::string format_shortest(double x);

}  // namespace imutrack
