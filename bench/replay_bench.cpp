// Replay throughput, samples per second, on BROAD trial 07 (52,518 samples, 10 columns): read and
// parse the log, track, format the orientation CSV (written to /dev/null).
//   build/bench/replay_bench
#include <benchmark/benchmark.h>
#include <zlib.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "imutrack/replay/replay.hpp"

namespace {

const std::string kTrial =
    std::string(IMUTRACK_SOURCE_DIR) + "/recordings/broad/07_undisturbed_fast_rotation_B.csv.gz";

// The bundled trial is gzip-compressed; the plain-CSV case reads a decompressed copy.
const std::string& plain_copy() {
  static const std::string path = [] {
    const auto p = (std::filesystem::temp_directory_path() / "imutrack_bench_07.csv").string();
    gzFile in = gzopen(kTrial.c_str(), "rb");
    std::ofstream out(p, std::ios::binary);
    char buf[1 << 16];
    for (int n; (n = gzread(in, buf, sizeof buf)) > 0;) out.write(buf, n);
    gzclose(in);
    return p;
  }();
  return path;
}

void replay(benchmark::State& state, const std::string& log, bool write_output) {
  imutrack::ReplayOptions options;
  options.log_path = log;
  if (write_output) options.output_path = "/dev/null";
  std::uint64_t samples = 0;
  for (auto _ : state) {
    const auto report = imutrack::run_replay(options);
    samples += report.counters.samples;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(samples));
}

void BM_ReplayPlainCsv(benchmark::State& state) {
  replay(state, plain_copy(), true);
}
void BM_ReplayGzipCsv(benchmark::State& state) {
  replay(state, kTrial, true);
}
void BM_ReplayPlainCsvNoOutput(benchmark::State& state) {
  replay(state, plain_copy(), false);
}

// Wall-clock time: a replay's reader and writer threads do their work off the timing thread.
BENCHMARK(BM_ReplayPlainCsv)->Name("replay_csv")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ReplayGzipCsv)->Name("replay_csv_gz")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ReplayPlainCsvNoOutput)
    ->Name("replay_csv_parse_only")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
