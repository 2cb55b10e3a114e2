#include "imutrack/logs/utc_time.hpp"

#include <cstdio>
#include <ctime>

namespace imutrack {

std::string utc_now_iso8601() {
  char buf[32];
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buf;
}

std::string utc_iso8601_ns(std::int64_t ns_since_1970) {
  constexpr std::int64_t kNsPerS = 1'000'000'000;
  std::int64_t s = ns_since_1970 / kNsPerS, ns = ns_since_1970 % kNsPerS;
  if (ns < 0) {
    ns += kNsPerS;
    --s;
  }
  const std::time_t t = s;
  std::tm utc{};
  gmtime_r(&t, &utc);
  char date[32], full[48];
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%S", &utc);
  std::snprintf(full, sizeof full, "%s.%09lldZ", date, static_cast<long long>(ns));
  return full;
}

std::optional<std::int64_t> parse_utc_iso8601_ns(std::string_view text) {
  std::tm utc{};
  const std::string s(text);
  const char* end = strptime(s.c_str(), "%Y-%m-%dT%H:%M:%S", &utc);
  if (!end) return std::nullopt;
  std::int64_t ns = 0;
  if (*end == '.') {
    std::int64_t scale = 100'000'000;
    for (++end; *end >= '0' && *end <= '9'; ++end, scale /= 10) ns += (*end - '0') * scale;
  }
  if (std::string_view(end) != "Z") return std::nullopt;
  return std::int64_t{timegm(&utc)} * 1'000'000'000 + ns;
}

}  // namespace imutrack
