// libFuzzer target for the web view's request handling: any bytes as the head of a request.
// Whatever they hold, the parser finds the head's end within them, returns views that lie inside
// them, a method of capitals and a target that starts with '/', and the Host check and the path
// split never read outside what they were given.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "imutrack/web/http_request.hpp"

namespace {

void expect_inside(std::string_view part, std::string_view whole) {
  if (part.empty()) return;
  if (part.data() < whole.data() || part.data() + part.size() > whole.data() + whole.size()) {
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace imutrack::web;
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const auto end = request_head_end(input);
  if (end && *end > input.size()) std::abort();
  const std::string_view head = end ? input.substr(0, *end) : input;
  if (const auto request = parse_request_head(head)) {
    expect_inside(request->method, head);
    expect_inside(request->target, head);
    expect_inside(request->host, head);
    if (request->target.empty() || request->target.front() != '/') std::abort();
    for (const char c : request->method) {
      if (c < 'A' || c > 'Z') std::abort();
    }
    expect_inside(request_path(request->target), request->target);
    host_names_this_server(request->host, 2949);
  }
  host_names_this_server(input, 80);
  return 0;
}
