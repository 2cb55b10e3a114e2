// libFuzzer target for one protocol decoder (IMUTRACK_FUZZ_PROTOCOL). Besides memory safety
// (ASan/UBSan), it checks the push-based contract: feeding the input in one piece and in chunks
// whose sizes the input itself picks must give the same samples and the same counters.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "imutrack/drivers/protocols/decoder.hpp"

namespace {

struct Recorder : imutrack::SampleSink {
  std::vector<double> values;  // time and gyro of every sample, in order
  void on_sample(const imutrack::DeviceSample& s) override {
    values.push_back(s.imu.t_s);
    for (int i = 0; i < 3; ++i) values.push_back(s.imu.gyro_rad_s[i]);
  }
};

bool same(const std::vector<double>& a, const std::vector<double>& b) {
  // Bitwise, so that NaNs decoded from random bytes compare equal to themselves.
  if (a.size() != b.size()) return false;
  return a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  imutrack::DecoderOptions options;
  options.ascii_columns = "t:ms,gx,gy,gz,ax:g,ay:g,az:g";
  auto whole = imutrack::make_decoder(IMUTRACK_FUZZ_PROTOCOL, options);
  auto chunked = imutrack::make_decoder(IMUTRACK_FUZZ_PROTOCOL, options);
  Recorder a, b;
  whole->feed({data, size}, 1.0, a);
  // Chunk sizes 1..16 from the bytes themselves, so the fuzzer explores the splits too.
  for (std::size_t i = 0; i < size;) {
    const std::size_t n = std::min<std::size_t>(size - i, 1 + (data[i] & 0x0F));
    chunked->feed({data + i, n}, 1.0, b);
    i += n;
  }
  const auto& ca = whole->counters();
  const auto& cb = chunked->counters();
  if (!same(a.values, b.values) || ca.frames != cb.frames ||
      ca.checksum_errors != cb.checksum_errors || ca.bytes_skipped != cb.bytes_skipped ||
      ca.truncated_frames != cb.truncated_frames) {
    std::abort();  // a chunking changed what was decoded
  }
  return 0;
}
