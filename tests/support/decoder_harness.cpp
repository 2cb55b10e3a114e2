#include "support/decoder_harness.hpp"

#include <fstream>
#include <iterator>
#include <stdexcept>

namespace imutrack::testing {

std::vector<std::uint8_t> hex_bytes(std::string_view hex) {
  std::vector<std::uint8_t> out;
  int pending = -1;
  for (char c : hex) {
    int v;
    if (c >= '0' && c <= '9') {
      v = c - '0';
    } else if (c >= 'a' && c <= 'f') {
      v = c - 'a' + 10;
    } else if (c >= 'A' && c <= 'F') {
      v = c - 'A' + 10;
    } else {
      continue;
    }
    if (pending < 0) {
      pending = v;
    } else {
      out.push_back(static_cast<std::uint8_t>(pending * 16 + v));
      pending = -1;
    }
  }
  if (pending >= 0) throw std::invalid_argument("odd number of hex digits");
  return out;
}

std::vector<std::uint8_t> read_binary(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string test_data(std::string_view name) {
  return std::string(IMUTRACK_SOURCE_DIR) + "/tests/data/" + std::string(name);
}

void feed_in_chunks(Decoder& decoder, std::span<const std::uint8_t> bytes, std::size_t chunk,
                    SampleSink& sink) {
  for (std::size_t i = 0; i < bytes.size(); i += chunk) {
    decoder.feed(bytes.subspan(i, std::min(chunk, bytes.size() - i)), 0.0, sink);
  }
}

}  // namespace imutrack::testing
