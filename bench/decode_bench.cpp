// Decoder throughput per protocol, in MB/s and samples/s on one core, fed in 4 KiB reads as a
// serial port delivers them: synthetic streams from each protocol's encoder (accel, gyro, and mag
// where the format has it), and the real 8,384-packet MIP capture.
//   build/bench/decode_bench
#include <benchmark/benchmark.h>

#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "imutrack/drivers/protocols/decoder.hpp"
#include "imutrack/drivers/protocols/encoder.hpp"

namespace {

struct CountingSink : imutrack::SampleSink {
  std::uint64_t samples = 0;
  void on_sample(const imutrack::DeviceSample& s) override { samples += s.has_gyro; }
};

std::vector<std::uint8_t> encoded_stream(const std::string& protocol) {
  auto encoder = imutrack::make_encoder(protocol);
  std::vector<std::uint8_t> bytes;
  for (int k = 0; k < 20000; ++k) {
    imutrack::ImuSample s;
    s.t_s = 0.001 * k;
    s.gyro_rad_s = {0.01 * (k % 100), -0.5, 0.25};
    s.accel_m_s2 = Eigen::Vector3d(0.1, -0.2, 9.81);
    s.mag_uT = Eigen::Vector3d(20, -5, 40);
    encoder->encode(s, bytes);
  }
  return bytes;
}

void decode(benchmark::State& state, const std::string& protocol,
            const std::vector<std::uint8_t>& bytes) {
  constexpr std::size_t kRead = 4096;
  std::uint64_t samples = 0;
  for (auto _ : state) {
    auto decoder = imutrack::make_decoder(protocol);
    CountingSink sink;
    for (std::size_t i = 0; i < bytes.size(); i += kRead) {
      decoder->feed({bytes.data() + i, std::min(kRead, bytes.size() - i)}, 0.0, sink);
    }
    samples += sink.samples;
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes.size()));
  state.SetItemsProcessed(static_cast<std::int64_t>(samples));
}

void BM_Decode(benchmark::State& state, const std::string& protocol) {
  static std::map<std::string, std::vector<std::uint8_t>> streams;
  auto& bytes = streams[protocol];
  if (bytes.empty()) bytes = encoded_stream(protocol);
  decode(state, protocol, bytes);
}

void BM_DecodeMipCapture(benchmark::State& state) {
  std::ifstream in(std::string(IMUTRACK_SOURCE_DIR) + "/tests/data/protocols/mip_data.bin",
                   std::ios::binary);
  const std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(in), {}};
  decode(state, "mip", bytes);
}

BENCHMARK_CAPTURE(BM_Decode, xsens, std::string("xsens"));
BENCHMARK_CAPTURE(BM_Decode, mip, std::string("mip"));
BENCHMARK_CAPTURE(BM_Decode, vectornav, std::string("vectornav"));
BENCHMARK_CAPTURE(BM_Decode, witmotion, std::string("witmotion"));
BENCHMARK_CAPTURE(BM_Decode, ascii_motioncal, std::string("ascii"));
BENCHMARK(BM_DecodeMipCapture)->Name("BM_Decode/mip_real_capture");

}  // namespace

BENCHMARK_MAIN();
