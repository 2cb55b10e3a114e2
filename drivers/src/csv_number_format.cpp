#include "imutrack/drivers/csv_number_format.hpp"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace imutrack {

namespace {
constexpr double kPowersOfTen[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9};
// |x| below this times 10⁹ stays below 2⁶³, so the integer path cannot overflow.
constexpr double kFixedLimit = 9e9;
}  // namespace

char* append_shortest(char* out, double x) {
  if (std::isnan(x)) {
    std::memcpy(out, "nan", 3);
    return out + 3;
  }
  return std::to_chars(out, out + 32, x).ptr;
}

char* append_fixed(char* out, double x, int decimals) {
  if (!(std::abs(x) < kFixedLimit) || decimals < 0 || decimals > 9) return append_shortest(out, x);
  // Scale and round once, then print the integer and the fraction as integers: an order of
  // magnitude faster than printf's or to_chars's fixed formatting, and identical for these ranges.
  const std::int64_t scaled = std::llround(x * kPowersOfTen[decimals]);
  std::uint64_t magnitude =
      scaled < 0 ? static_cast<std::uint64_t>(-scaled) : static_cast<std::uint64_t>(scaled);
  if (scaled < 0) *out++ = '-';
  const auto unit = static_cast<std::uint64_t>(kPowersOfTen[decimals]);
  out = std::to_chars(out, out + 24, magnitude / unit).ptr;
  if (decimals == 0) return out;
  *out++ = '.';
  std::uint64_t fraction = magnitude % unit;
  for (int i = decimals - 1; i >= 0; --i) {
    out[i] = static_cast<char>('0' + fraction % 10);
    fraction /= 10;
  }
  return out + decimals;
}

std::string format_shortest(double x) {
  char buf[32];
  return std::string(buf, append_shortest(buf, x));
}

}  // namespace imutrack
