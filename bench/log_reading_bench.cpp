// What reading a log costs per sample, by format: every sample of each LOG taken from
// bags::open_log_samples (the reader replay, calibrate and allan use), nothing done with them.
// Prints, for each log, the samples and the best of RUNS whole reads in ns a sample, opening
// included. tests/bags/make_robotics_logs.py writes one log in every format
// (docs/robotics-logs.md says how, and what it measured).
//   taskset -c 1 build/bench/log_reading_bench RUNS LOG...
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "imutrack/bags/log_samples.hpp"

namespace {

struct Reading {
  long long samples = 0;
  double seconds = 0;
};

Reading read_whole(const std::string& path) {
  const auto start = std::chrono::steady_clock::now();
  const auto source = imutrack::bags::open_log_samples(path);
  Reading reading;
  double checksum = 0;  // uses every sample, so no read is optimized away
  for (imutrack::ImuSample s; source->next(s);) {
    ++reading.samples;
    checksum += s.gyro_rad_s.x();
  }
  reading.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (checksum == 1e300) std::puts("");
  return reading;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3 || std::atoi(argv[1]) < 1) {
    std::fprintf(stderr, "usage: log_reading_bench RUNS LOG...\n");
    return 2;
  }
  const int runs = std::atoi(argv[1]);
  std::printf("%-40s %10s %12s\n", "log", "samples", "ns/sample");
  try {
    for (int i = 2; i < argc; ++i) {
      Reading best{0, 1e300};
      for (int run = 0; run < runs; ++run) {
        const Reading r = read_whole(argv[i]);
        if (r.seconds < best.seconds) best = r;
      }
      const std::string name = std::string(argv[i]).substr(std::string(argv[i]).rfind('/') + 1);
      std::printf("%-40s %10lld %12.0f\n", name.c_str(), best.samples,
                  best.samples > 0 ? best.seconds * 1e9 / static_cast<double>(best.samples) : 0.0);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "log_reading_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
