#include "imutrack/logs/utc_time.hpp"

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

}  // namespace imutrack
