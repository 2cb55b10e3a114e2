#include "imutrack/replay/usable_cpus.hpp"

#include <sched.h>

#include <algorithm>
#include <thread>

namespace imutrack {

unsigned usable_cpus() {
#ifdef CPU_COUNT
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) {
    return static_cast<unsigned>(std::max(CPU_COUNT(&set), 1));
  }
#endif
  return std::max(1u, std::thread::hardware_concurrency());
}

}  // namespace imutrack
