// Range checks for numeric options whose failure messages say what was expected in plain words
// (CLI11's own PositiveNumber prints the limits of a double, 300 digits long).
#pragma once

#include <CLI/CLI.hpp>
#include <cmath>
#include <string>

namespace imutrack::cli {

/// v is finite and ≥ 0: what every time constant and threshold must be.
inline bool is_non_negative(double v) {
  return std::isfinite(v) && v >= 0;
}

/// Parses text as a number of 0 or more; false for anything else.
inline bool parse_non_negative(const std::string& text, double& v) {
  return CLI::detail::lexical_cast(text, v) && is_non_negative(v);
}

namespace detail {
inline CLI::Validator number_check(bool (*accept)(double), const char* expected, const char* name) {
  return CLI::Validator(
      [accept, expected](std::string& text) -> std::string {
        double v = 0;
        if (!CLI::detail::lexical_cast(text, v) || !std::isfinite(v) || !accept(v)) {
          return std::string("expected ") + expected + ", got \"" + text + "\"";
        }
        return {};
      },
      name);
}
}  // namespace detail

/// A finite number > 0.
inline const CLI::Validator positive_number =
    detail::number_check([](double v) { return v > 0; }, "a number above 0", "POSITIVE");
/// A finite number ≥ 0.
inline const CLI::Validator non_negative_number =
    detail::number_check(is_non_negative, "a number of 0 or more", "NONNEGATIVE");

/// A whole number > 0 (a baud rate, a count).
inline const CLI::Validator positive_integer(
    [](std::string& text) -> std::string {
      long long v = 0;
      if (!CLI::detail::lexical_cast(text, v) || v <= 0) {
        return "expected a whole number above 0, got \"" + text + "\"";
      }
      return {};
    },
    "POSITIVE");

/// Permission bits in octal, such as 0660 (three or four octal digits, at most 0777).
inline const CLI::Validator octal_mode(
    [](std::string& text) -> std::string {
      const bool digits = !text.empty() && text.size() <= 4 &&
                          text.find_first_not_of("01234567") == std::string::npos;
      // Read, write and execute for owner, group and others: setuid, setgid and sticky mean
      // nothing on a socket, and a mode beyond 0777 is a typo.
      if (!digits || std::stoul(text, nullptr, 8) > 0777) {
        return "expected permission bits in octal from 0 to 0777 such as 0660, got \"" + text +
               "\"";
      }
      return {};
    },
    "OCTAL");

}  // namespace imutrack::cli
