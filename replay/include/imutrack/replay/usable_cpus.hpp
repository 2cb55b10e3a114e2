// How many CPUs this process may run on: those of its affinity mask (taskset, a container's
// cpuset), not the machine's count. A replay pipelines its stages on threads only when there is
// more than one; --batch runs this many logs at once by default.
#pragma once

namespace imutrack {

/// At least 1.
unsigned usable_cpus();

}  // namespace imutrack
