// Feeding bytes to a decoder in tests: hex strings to bytes, a sink that keeps what it gets, and
// chunked feeding.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "imutrack/drivers/protocols/decoder.hpp"

namespace imutrack::testing {

/// "FA FF 36 ..." (spaces optional) to bytes.
std::vector<std::uint8_t> hex_bytes(std::string_view hex);

/// The whole content of a binary file.
std::vector<std::uint8_t> read_binary(const std::string& path);

/// Path of a file under tests/data.
std::string test_data(std::string_view name);

struct CollectingSink : SampleSink {
  std::vector<DeviceSample> samples;
  void on_sample(const DeviceSample& s) override { samples.push_back(s); }
};

/// Feeds bytes in chunks of `chunk` bytes (the last may be shorter), all at host time 0.
void feed_in_chunks(Decoder& decoder, std::span<const std::uint8_t> bytes, std::size_t chunk,
                    SampleSink& sink);

}  // namespace imutrack::testing
