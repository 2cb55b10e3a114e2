// libFuzzer target for the robotics-log readers: any bytes as an MCAP file or a ROS 1 bag (the
// fuzzer's input behind either format's magic), counted whole by read_log_contents (every
// record, chunk and Imu/MagneticField message), then read as samples by open_topic_samples
// (through the file's index, when read_log_index finds one), or refused with an IoError or an
// OptionError. The error must be one line naming the file; nothing may read out of bounds.
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <string>

#include "imutrack/bags/log_index.hpp"
#include "imutrack/bags/topic_sample_source.hpp"
#include "imutrack/bags/topic_statistics.hpp"
#include "imutrack/logs/io_error.hpp"
#include "imutrack/logs/option_error.hpp"

namespace {

void read_as(const std::string& magic, const std::uint8_t* data, std::size_t size) {
  const int fd = memfd_create("imutrack-fuzz-topics", MFD_CLOEXEC);
  if (fd < 0 || write(fd, magic.data(), magic.size()) != static_cast<ssize_t>(magic.size()) ||
      write(fd, data, size) != static_cast<ssize_t>(size)) {
    std::abort();
  }
  const std::string path = "/proc/self/fd/" + std::to_string(fd);
  try {
    const imutrack::bags::LogContents contents = imutrack::bags::read_log_contents(path);
    for (const auto& t : contents.topics) {
      if (t.with_orientation > t.count) std::abort();
    }
  } catch (const imutrack::IoError& e) {
    const std::string message = e.what();
    if (message.rfind(path, 0) != 0 || message.find('\n') != std::string::npos) std::abort();
  }
  try {
    (void)imutrack::bags::read_log_index(path);
    const auto samples = imutrack::bags::open_topic_samples(path, {});
    for (imutrack::ImuSample s; samples->next(s);) {
    }
  } catch (const imutrack::IoError& e) {
    const std::string message = e.what();
    if (message.rfind(path, 0) != 0 || message.find('\n') != std::string::npos) std::abort();
  } catch (const imutrack::OptionError& e) {
    if (std::string(e.what()).find('\n') != std::string::npos) std::abort();
  }
  close(fd);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The first byte picks the format, so one corpus serves both.
  if (size == 0) return 0;
  read_as(data[0] & 1 ? std::string("#ROSBAG V2.0\n") : std::string("\x89MCAP0\r\n", 8), data + 1,
          size - 1);
  return 0;
}
