// libFuzzer target for the sample-log reader: any bytes as a log (plain or gzip), read to the end
// or to its IoError. The error must be one line naming the file.
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <string>

#include "imutrack/logs/io_error.hpp"
#include "imutrack/logs/sample_log_reader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const int fd = memfd_create("imutrack-fuzz-log", MFD_CLOEXEC);
  if (fd < 0 || write(fd, data, size) != static_cast<ssize_t>(size)) std::abort();
  const std::string path = "/proc/self/fd/" + std::to_string(fd);
  try {
    imutrack::SampleLogReader reader(path);
    imutrack::ImuSample s;
    double previous = -1e308;
    while (reader.next(s)) {
      if (!(s.t_s > previous)) std::abort();  // the reader promises increasing time
      previous = s.t_s;
    }
  } catch (const imutrack::IoError& e) {
    const std::string message = e.what();
    if (message.rfind(path, 0) != 0 || message.find('\n') != std::string::npos) std::abort();
  }
  close(fd);
  return 0;
}
