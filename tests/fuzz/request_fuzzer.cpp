// libFuzzer target for the daemon's request path: any bytes, split into lines as the server
// splits them, parsed as requests and answered. Every reply must be one line of valid JSON,
// whatever the request held (invalid UTF-8, control bytes, any length).
#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "imutrack/daemon/json_protocol.hpp"

namespace {

void expect_one_json_line(std::string_view reply) {
  if (reply.empty() || reply.back() != '\n' || reply.find('\n') != reply.size() - 1) std::abort();
  if (!nlohmann::json::accept(reply.substr(0, reply.size() - 1))) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  std::size_t begin = 0;
  while (begin <= input.size()) {
    const std::size_t end = std::min(input.find('\n', begin), input.size());
    const std::string_view line = input.substr(begin, end - begin);
    std::string error;
    if (const auto request = imutrack::daemon::parse_request(line, error)) {
      if (!error.empty()) std::abort();
      char out[imutrack::daemon::kMaxLineBytes];
      imutrack::Estimate e;
      const std::size_t n = imutrack::daemon::format_estimate(out, "POLL", e);
      expect_one_json_line(std::string_view(out, n));
    } else {
      if (error.empty() || error.find('\n') != std::string::npos) std::abort();
      expect_one_json_line(imutrack::daemon::format_error(error));
    }
    // What the daemon echoes of a client or a device (a path, a request) is valid JSON too.
    expect_one_json_line(imutrack::daemon::to_line({{"echo", std::string(line)}}));
    begin = end + 1;
  }
  return 0;
}
