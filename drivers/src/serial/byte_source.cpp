#include "imutrack/drivers/serial/byte_source.hpp"

#include <time.h>

namespace imutrack {

double host_monotonic_s() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

}  // namespace imutrack
