// A recorded log through the library, as `imutrack replay` does: track every sample, write the
// orientation CSV, and score it against ground truth when a truth log is given.
//   replay_log LOG [TRUTH [SEGMENTS]]
#include <cstdio>
#include <exception>

#include "imutrack/replay/replay.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: replay_log LOG [TRUTH [SEGMENTS]]\n");
    return 2;
  }
  imutrack::ReplayOptions options;
  options.log_path = argv[1];
  if (argc > 2) options.truth_path = argv[2];
  if (argc > 3) options.segments_path = argv[3];
  try {
    const imutrack::ReplayReport report = imutrack::run_replay(options);
    std::printf("%llu samples, mode %s\n", static_cast<unsigned long long>(report.counters.samples),
                imutrack::tracking_mode_name(report.mode));
    if (report.score) {
      std::printf("RMS error: total %.3f deg, heading %.3f deg, inclination %.3f deg\n",
                  report.score->rms.total_deg(), report.score->rms.heading_deg(),
                  report.score->rms.inclination_deg());
    }
  } catch (const std::exception& e) {  // IoError (bad input) or std::invalid_argument
    std::fprintf(stderr, "replay_log: %s\n", e.what());
    return 1;
  }
  return 0;
}
