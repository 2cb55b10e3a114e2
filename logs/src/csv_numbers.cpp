#include "imutrack/logs/csv_numbers.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace imutrack {

namespace {

constexpr double kPowersOfTen[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                   1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                   1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

// Clinger's fast path: a decimal with at most 15 significant digits is m · 10^e with m exactly
// representable (m < 2^53); for |e| ≤ 22 so is 10^e, and one IEEE multiplication or division of
// two exact values is correctly rounded -- the same double from_chars returns. Anything else
// (more digits, larger exponents, nan, inf) is left to from_chars.
bool parse_fast_path(const char* p, const char* end, double& value) {
  bool negative = false;
  if (p != end && (*p == '-' || *p == '+')) negative = *p++ == '-';
  std::uint64_t mantissa = 0;
  int digits = 0;
  int exponent = 0;
  const char* start = p;
  while (p != end && *p >= '0' && *p <= '9') {
    if (mantissa != 0 || *p != '0') ++digits;
    mantissa = mantissa * 10 + static_cast<unsigned>(*p++ - '0');
  }
  bool any_digit = p != start;
  if (p != end && *p == '.') {
    const char* fraction = ++p;
    while (p != end && *p >= '0' && *p <= '9') {
      if (mantissa != 0 || *p != '0') ++digits;
      mantissa = mantissa * 10 + static_cast<unsigned>(*p++ - '0');
    }
    exponent = -static_cast<int>(p - fraction);
    any_digit = any_digit || p != fraction;
  }
  if (!any_digit || digits > 15) return false;
  if (p != end && (*p == 'e' || *p == 'E')) {
    ++p;
    bool negative_exponent = false;
    if (p != end && (*p == '-' || *p == '+')) negative_exponent = *p++ == '-';
    if (p == end) return false;
    int e = 0;
    while (p != end && *p >= '0' && *p <= '9' && e < 1000) e = e * 10 + (*p++ - '0');
    exponent += negative_exponent ? -e : e;
  }
  if (p != end || exponent < -22 || exponent > 22) return false;
  double v = static_cast<double>(mantissa);
  v = exponent < 0 ? v / kPowersOfTen[-exponent] : v * kPowersOfTen[exponent];
  value = negative ? -v : v;
  return true;
}

// "00" .. "99": two digits per table look-up when printing.
constexpr char kDigitPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

// Writes `count` digits of value (< 10^count), zero-padded, right-aligned ending at out + count.
void write_digits(char* out, std::uint64_t value, int count) {
  char* p = out + count;
  while (count >= 2) {
    p -= 2;
    std::memcpy(p, kDigitPairs + 2 * (value % 100), 2);
    value /= 100;
    count -= 2;
  }
  if (count == 1) *--p = static_cast<char>('0' + value % 10);
}

// |x| below this times 10⁹ stays below 2⁶³, so the integer path cannot overflow.
constexpr double kFixedLimit = 9e9;

}  // namespace

bool parse_number(std::string_view field, double& value) {
  const char* p = field.data();
  const char* end = p + field.size();
  if (parse_fast_path(p, end, value)) return true;
  // std::from_chars refuses a leading '+', which other tools write.
  if (p != end && *p == '+') ++p;
  if (p == end) return false;
  const auto [stop, ec] = std::from_chars(p, end, value);
  return ec == std::errc() && stop == end;
}

char* append_text(char* out, std::string_view text) {
  std::memcpy(out, text.data(), text.size());
  return out + text.size();
}

char* append_shortest(char* out, double x) {
  if (std::isnan(x)) {
    std::memcpy(out, "nan", 3);
    return out + 3;
  }
  return std::to_chars(out, out + 32, x).ptr;
}

char* append_fixed(char* out, double x, int decimals) {
  if (!(std::abs(x) < kFixedLimit) || decimals < 0 || decimals > 9) return append_shortest(out, x);
  // Scale and round once (half away from zero), then print the integer and the fraction as
  // integers: much faster than printf's or to_chars's fixed formatting, and the same digits.
  const double scaled = std::abs(x) * kPowersOfTen[decimals] + 0.5;
  const auto magnitude = static_cast<std::uint64_t>(scaled);
  if (x < 0 && magnitude != 0) *out++ = '-';
  const auto unit = static_cast<std::uint64_t>(kPowersOfTen[decimals]);
  const std::uint64_t whole = magnitude / unit;
  if (whole < 10) {
    *out++ = static_cast<char>('0' + whole);
  } else {
    out = std::to_chars(out, out + 24, whole).ptr;
  }
  if (decimals == 0) return out;
  *out++ = '.';
  write_digits(out, magnitude % unit, decimals);
  return out + decimals;
}

std::string format_shortest(double x) {
  char buf[32];
  return std::string(buf, append_shortest(buf, x));
}

}  // namespace imutrack
