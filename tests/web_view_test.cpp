// The web view's server (web/live_view.hpp) as a browser sees it, over HTTP on loopback: the
// files, the flags, the event stream and its rate, the page limit, and the errors at start.
// tests/web/browser_view_test.py drives the page itself in Chromium.
#include <gtest/gtest.h>

#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "imutrack/logs/io_error.hpp"
#include "imutrack/web/live_view.hpp"
#include "support/local_view.hpp"
// After Eigen (through live_view.hpp): httplib.h brings <resolv.h>, whose `_res` macro breaks
// Eigen's headers included after it.
#include <httplib.h>

namespace imutrack::web {
namespace {

using testing::local_view;
using testing::port_of;

std::string att_line(int seq) {
  return "{\"class\":\"ATT\",\"time\":" + std::to_string(seq * 0.001) +
         ",\"seq\":" + std::to_string(seq) + "}\n";
}

/// The events of one stream read for `seconds`: (name, data) pairs.
std::vector<std::pair<std::string, std::string>> read_events(int port, double seconds) {
  httplib::Client client("127.0.0.1", port);
  client.set_read_timeout(5, 0);
  std::string bytes;
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  client.Get("/events", [&](const char* data, std::size_t n) {
    bytes.append(data, n);
    return std::chrono::steady_clock::now() < until;
  });
  std::vector<std::pair<std::string, std::string>> events;
  std::size_t at = 0;
  for (std::size_t end; (end = bytes.find("\n\n", at)) != std::string::npos; at = end + 2) {
    const std::string block = bytes.substr(at, end - at);
    const auto name = block.find("event: "), data = block.find("\ndata: ");
    if (name == 0 && data != std::string::npos) {
      events.emplace_back(block.substr(7, data - 7), block.substr(data + 7));
    }
  }
  return events;
}

TEST(LiveView, ServesThePageThreeJsAndTheStatusFlagsInWords) {
  LiveView view(local_view());
  httplib::Client client("127.0.0.1", port_of(view));
  const auto page = client.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("<script src=\"three.js\">"), std::string::npos);
  client.set_follow_location(true);
  const auto three = client.Get("/three.js");
  ASSERT_TRUE(three);
  EXPECT_EQ(three->status, 200);
  EXPECT_NE(three->body.find("REVISION"), std::string::npos) << "not three.js";
  const auto flags = client.Get("/flags.json");
  ASSERT_TRUE(flags);
  EXPECT_NE(flags->body.find("\"256\":\"at_rest\""), std::string::npos) << flags->body;
  EXPECT_NE(flags->body.find("\"512\":\"accel_rejected\""), std::string::npos);
  const auto missing = client.Get("/no-such-file");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404);
}

TEST(LiveView, StreamsTheNewestEstimateAtMostAtItsRateAndTheDeviceReport) {
  LiveViewConfig config = local_view();
  config.rate_hz = 20.0;
  LiveView view(config);
  view.on_device("{\"class\":\"DEVICE\",\"connected\":true}\n");
  // The daemon's loop at 1 kHz for the stream's whole second.
  std::atomic<bool> done{false};
  std::atomic<int> last_seq{0};
  std::thread loop([&] {
    const Estimate e;
    for (int seq = 1; !done.load(); ++seq) {
      const std::string line = att_line(seq);
      view.on_estimate(e, line);
      last_seq.store(seq);
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  });
  const auto events = read_events(port_of(view), 1.0);
  done.store(true);
  loop.join();

  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.front().first, "device");
  EXPECT_EQ(events.front().second, "{\"class\":\"DEVICE\",\"connected\":true}");
  int att = 0, previous_seq = 0;
  for (const auto& [name, data] : events) {
    if (name != "att") continue;
    ++att;
    const int seq = std::stoi(data.substr(data.rfind(':') + 1));
    EXPECT_GT(seq, previous_seq) << "the stream went back or repeated an estimate";
    previous_seq = seq;
  }
  // At most 20 a second (plus the one sent at connection), and skipping: never a backlog.
  EXPECT_LE(att, 22);
  EXPECT_GE(att, 5);
  EXPECT_GT(last_seq.load(), 10 * att) << "estimates were queued, not skipped";
}

TEST(LiveView, APageThatStopsReadingIsDroppedAndTheLoopNeverWaitsForIt) {
  LiveViewConfig config = local_view();
  config.rate_hz = 1000.0;
  config.write_timeout_s = 0.2;
  LiveView view(config);
  // A browser tab that stopped reading: a small receive window, never drained.
  const int tab = ::socket(AF_INET, SOCK_STREAM, 0);
  const int small = 2048;
  ::setsockopt(tab, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = htons(static_cast<std::uint16_t>(port_of(view)));
  ASSERT_EQ(::connect(tab, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  const std::string request =
      "GET /events HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port_of(view)) + "\r\n\r\n";
  ASSERT_EQ(::send(tab, request.data(), request.size(), 0), static_cast<ssize_t>(request.size()));
  while (view.pages_streaming() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));

  // The loop goes on at 1 kHz with long lines; the page's thread blocks on the full socket,
  // gives up after the write timeout, and the page is gone.
  const std::string line = "{\"class\":\"ATT\",\"pad\":\"" + std::string(900, 'x') + "\"}\n";
  const Estimate e;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  std::uint64_t puts = 0;
  double longest_put_s = 0.0;
  while (view.pages_streaming() > 0 && std::chrono::steady_clock::now() < until) {
    const auto before = std::chrono::steady_clock::now();
    view.on_estimate(e, line);
    longest_put_s =
        std::max(longest_put_s,
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - before).count());
    ++puts;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_EQ(view.pages_streaming(), 0u) << "the stalled page was never dropped";
  EXPECT_GT(puts, 100u);
  // Had a put waited for the blocked page, it would have taken the write timeout (0.2 s).
  EXPECT_LT(longest_put_s, 0.1);
  ::close(tab);
  // And the view serves the next page as before.
  const auto events = read_events(port_of(view), 0.3);
  EXPECT_FALSE(events.empty());
}

TEST(LiveView, RefusesOnePageMoreThanItsLimit) {
  LiveViewConfig config = local_view();
  config.max_pages = 1;
  LiveView view(config);
  std::thread first([&] { read_events(port_of(view), 1.5); });
  while (view.pages_streaming() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  httplib::Client client("127.0.0.1", port_of(view));
  const auto second = client.Get("/events");
  ASSERT_TRUE(second);
  EXPECT_EQ(second->status, 503);
  first.join();
}

TEST(LiveView, SaysWhatIsWrongAtStart) {
  auto message_of = [](const LiveViewConfig& c) -> std::string {
    try {
      LiveView view(c);
    } catch (const std::exception& e) {
      return e.what();
    }
    return "(no error)";
  };
  LiveViewConfig c = local_view();
  c.page_dir = "/nonexistent/page";
  EXPECT_EQ(message_of(c),
            "the web view's page files are missing: no /nonexistent/page/index.html");
  c = local_view();
  c.three_js_path = "/nonexistent/three.min.js";
  EXPECT_EQ(message_of(c),
            "the web view's three.js is missing: no /nonexistent/three.min.js (Debian's package "
            "libjs-three has it)");
  c = local_view();
  c.address = "unix:/tmp/view.sock";
  EXPECT_EQ(message_of(c),
            "address: unix:/tmp/view.sock: expected HOST:PORT (a web page needs TCP)");
  c = local_view();
  c.address = "127.0.0.1:99999";
  EXPECT_NE(message_of(c).find("address: 127.0.0.1:99999: "), std::string::npos);

  LiveView holder(local_view());
  c = local_view();
  c.address = "127.0.0.1:" + std::to_string(port_of(holder));
  EXPECT_EQ(message_of(c), "the web view cannot listen on " + c.address +
                               " (in use, or not an address of this machine)");
}

}  // namespace
}  // namespace imutrack::web
