#include "imutrack/logs/csv_numbers.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <utility>

namespace imutrack {

namespace {

constexpr double kPowersOfTen[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                   1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                   1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

}  // namespace

// Clinger's fast path: a decimal m · 10^e with m exactly representable (m ≤ 2^53) and |e| ≤ 22
// (so that 10^e is exact too) is one IEEE multiplication or division of two exact values, which
// is correctly rounded -- the same double from_chars returns. At most 19 digits are read (m stays
// below 2^64); anything else (more digits, larger exponents, nan, inf) is left to from_chars.
const char* parse_plain_number(const char* p, const char* end, double& value) {
  bool negative = false;
  if (p != end && (*p == '-' || *p == '+')) negative = *p++ == '-';
  std::uint64_t mantissa = 0;
  int exponent = 0;
  const char* start = p;
  while (p != end && static_cast<unsigned char>(*p - '0') <= 9) {
    mantissa = mantissa * 10 + static_cast<unsigned char>(*p++ - '0');
  }
  std::ptrdiff_t digits = p - start;
  if (p != end && *p == '.') {
    const char* fraction = ++p;
    while (p != end && static_cast<unsigned char>(*p - '0') <= 9) {
      mantissa = mantissa * 10 + static_cast<unsigned char>(*p++ - '0');
    }
    exponent = -static_cast<int>(p - fraction);
    digits += p - fraction;
  }
  constexpr std::uint64_t kExactMantissa = std::uint64_t{1} << 53;
  if (digits == 0 || digits > 19 || mantissa > kExactMantissa) return nullptr;
  if (p != end && (*p == 'e' || *p == 'E')) {
    ++p;
    bool negative_exponent = false;
    if (p != end && (*p == '-' || *p == '+')) negative_exponent = *p++ == '-';
    const char* exponent_digits = p;
    int e = 0;
    while (p != end && *p >= '0' && *p <= '9' && e < 1000) e = e * 10 + (*p++ - '0');
    if (p == exponent_digits) return nullptr;
    exponent += negative_exponent ? -e : e;
  }
  if (exponent < -22 || exponent > 22) return nullptr;
  double v = static_cast<double>(mantissa);
  v = exponent < 0 ? v / kPowersOfTen[-exponent] : v * kPowersOfTen[exponent];
  value = negative ? -v : v;
  return p;
}

namespace {

// "00" .. "99": two digits per table look-up when printing.
constexpr char kDigitPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

// Writes Count digits of value (< 10^Count), zero-padded, from out. The digits are split in
// halves, and the halves in halves, down to pairs: every division is by a constant (a
// multiplication, not a 64-bit divide), and the pairs do not wait on each other, as they would
// in a loop that divides by 100 again and again.
template <int Count>
void write_digits(char* out, std::uint64_t value) {
  if constexpr (Count == 9) {
    // Nine digits, the orientation file's: value · ⌈2^57 / 10^8⌉ holds the first digit above bit
    // 57 and the rest as a binary fraction below it, which each · 100 moves two digits up (James
    // Anhalt's method; checked against division for every value below 10^9).
    constexpr std::uint64_t kFraction = (std::uint64_t{1} << 57) - 1;
    std::uint64_t y = value * 1441151881u;
    *out = static_cast<char>('0' + (y >> 57));
    for (int pair = 0; pair < 4; ++pair) {
      y = (y & kFraction) * 100;
      std::memcpy(out + 1 + 2 * pair, kDigitPairs + 2 * (y >> 57), 2);
    }
  } else if constexpr (Count == 1) {
    *out = static_cast<char>('0' + value);
  } else if constexpr (Count == 2) {
    std::memcpy(out, kDigitPairs + 2 * value, 2);
  } else if constexpr (Count > 2) {
    constexpr int kLow = Count / 2 + (Count / 2) % 2;  // an even count of digits where it can
    constexpr auto kSplit = static_cast<std::uint64_t>(kPowersOfTen[kLow]);
    write_digits<Count - kLow>(out, value / kSplit);
    write_digits<kLow>(out + (Count - kLow), value % kSplit);
  }
}

// |x| below this times 10⁹ stays below 2⁶³, so the integer path cannot overflow.
constexpr double kFixedLimit = 9e9;

}  // namespace

bool parse_number(std::string_view field, double& value) {
  const char* p = field.data();
  const char* end = p + field.size();
  if (const char* stop = parse_plain_number(p, end, value); stop != nullptr && stop == end) {
    return true;
  }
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

namespace {

// append_fixed for |x| < kFixedLimit: scale and round once (half away from zero), then print the
// integer and the fraction as integers: much faster than printf's or to_chars's fixed formatting,
// and the same digits.
template <int Decimals>
char* append_fixed_digits(char* out, double x) {
  constexpr auto kUnit = static_cast<std::uint64_t>(kPowersOfTen[Decimals]);
  const double scaled = std::abs(x) * kPowersOfTen[Decimals] + 0.5;
  const auto magnitude = static_cast<std::uint64_t>(scaled);
  if (x < 0 && magnitude != 0) *out++ = '-';
  const std::uint64_t whole = magnitude / kUnit;
  if (whole < 10) {
    *out++ = static_cast<char>('0' + whole);
  } else {
    out = std::to_chars(out, out + 24, whole).ptr;
  }
  if constexpr (Decimals == 0) {
    return out;
  } else {
    *out++ = '.';
    write_digits<Decimals>(out, magnitude % kUnit);
    return out + Decimals;
  }
}

template <int... Decimals>
constexpr auto fixed_formatters(std::integer_sequence<int, Decimals...>) {
  return std::array<char* (*)(char*, double), sizeof...(Decimals)>{&append_fixed<Decimals>...};
}

}  // namespace

template <int Decimals>
char* append_fixed(char* out, double x) {
  static_assert(Decimals >= 0 && Decimals <= 9);
  if (!(std::abs(x) < kFixedLimit)) [[unlikely]] {
    return append_shortest(out, x);
  }
  return append_fixed_digits<Decimals>(out, x);
}

char* append_fixed(char* out, double x, int decimals) {
  // One for each count of decimals, 0 to 9.
  static constexpr auto kFormatters = fixed_formatters(std::make_integer_sequence<int, 10>());
  if (decimals < 0 || decimals > 9) return append_shortest(out, x);
  return kFormatters[static_cast<std::size_t>(decimals)](out, x);
}

template char* append_fixed<0>(char*, double);
template char* append_fixed<1>(char*, double);
template char* append_fixed<2>(char*, double);
template char* append_fixed<3>(char*, double);
template char* append_fixed<4>(char*, double);
template char* append_fixed<5>(char*, double);
template char* append_fixed<6>(char*, double);
template char* append_fixed<7>(char*, double);
template char* append_fixed<8>(char*, double);
template char* append_fixed<9>(char*, double);

std::string format_shortest(double x) {
  char buf[32];
  return std::string(buf, append_shortest(buf, x));
}

}  // namespace imutrack
