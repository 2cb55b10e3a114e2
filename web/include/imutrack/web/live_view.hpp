// The daemon's web page: `imutrack run --http 127.0.0.1:2949` serves a page that shows the live
// orientation as a 3D body (three.js, from Debian's libjs-three), with roll, pitch and yaw, the
// rate and bias, the status flags in words, and the device's and decoder's counters.
//
// The page's files and three.js are read into memory at start (page_files.hpp): nothing else is
// served and nothing comes from the internet. The estimates reach the page as Server-Sent Events
// (GET /events): "att" events carry the protocol's ATT lines at most `rate_hz` times a second,
// "device" events its DEVICE line once a second. A browser that connects again (after the daemon
// restarted, say) is told to do so within a second.
//
// One thread serves every connection from one poll() loop, so no number of slow connections can
// take the threads a page needs (cpp-httplib's thread per connection could be held by 20 that
// sent a header line a second). What a connection may cost is bounded: a request head within
// head_timeout_s and kMaxRequestHead bytes, no body, one request (answered with
// "Connection: close": a pipelined second one is refused by the close), at most
// max_connections_per_address at once from one address (a new one takes the place of the oldest
// still waiting for its head), a socket that takes nothing of what
// waits for it for write_timeout_s closed, and a Host header that names this machine by address
// or as localhost (never a name another site's DNS could point here). The daemon's loop only
// puts lines into LatestLine mailboxes, which never wait, so a slow page skips estimates and
// holds up nothing.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "imutrack/daemon/listen_address.hpp"
#include "imutrack/daemon/live_sink.hpp"
#include "imutrack/web/http_request.hpp"
#include "imutrack/web/latest_line.hpp"

namespace imutrack::web {

struct HttpConnection;
class PageFiles;

struct LiveViewConfig {
  /// HOST:PORT or [IPV6]:PORT (daemon/listen_address.hpp); loopback by default, other hosts
  /// only when given. Port 0 picks a free one.
  std::string address = "127.0.0.1:2949";
  std::string page_dir;          ///< the page's files (index.html, view.js, style.css)
  std::string three_js_path;     ///< three.min.js (Debian: /usr/share/javascript/three/)
  double rate_hz = 30.0;         ///< most "att" events a second to one page (its display rate)
  std::size_t max_pages = 16;    ///< most pages streaming at once; one more gets 503
  double write_timeout_s = 2.0;  ///< a socket that takes nothing of its bytes this long is closed
  double head_timeout_s = 5.0;   ///< a request's head must have come within this of connecting
  /// Most connections open at once from one address (its pages and their files); past that a
  /// connection is closed at once.
  std::size_t max_connections_per_address = 8;
};

class LiveView final : public daemon::LiveSink {
 public:
  /// Binds the address and starts serving. Throws IoError naming the address or file that
  /// failed (port in use, no page files, no three.js, a page file that links out of its folder).
  explicit LiveView(LiveViewConfig config);
  ~LiveView() override;

  /// "http://127.0.0.1:2949/", with the port actually bound.
  const std::string& url() const { return url_; }

  void on_estimate(const Estimate& estimate, std::string_view att_line) noexcept override;
  void on_device(std::string_view device_line) noexcept override;

  std::size_t pages_streaming() const { return streams_.load(); }
  std::size_t connections() const { return open_.load(); }
  /// Estimates the loop put while the view's thread was copying the previous one.
  std::uint64_t skipped_estimates() const { return estimate_.skipped(); }

 private:
  void listen_on(const daemon::ListenAddress& where);
  void run();  ///< the view's thread
  void accept_connections(double now_s);
  /// One round for a connection; false when it is to be closed.
  bool serve(HttpConnection& c, short events, double now_s);
  void answer(HttpConnection& c, const std::optional<RequestHead>& head, double now_s);
  void start_stream(HttpConnection& c, double now_s);
  void stream_to(HttpConnection& c, double now_s);
  bool make_room_for(const std::string& peer);
  void close_connection(std::size_t index);

  LiveViewConfig config_;
  std::unique_ptr<PageFiles> files_;
  int listen_fd_ = -1;
  int wake_fd_ = -1;
  int port_ = 0;
  std::string url_;
  std::vector<std::unique_ptr<HttpConnection>> connections_;  ///< the view's thread's alone
  LatestLine estimate_{1024};                                 ///< json_protocol.hpp's kMaxLineBytes
  LatestLine device_{4096};  ///< a DEVICE report with long paths and an error still fits
  std::string line_;         ///< a line taken out of a mailbox (the view's thread's)
  std::atomic<std::size_t> streams_{0}, open_{0};
  std::atomic<bool> stopping_{false};
  std::thread thread_;
};

}  // namespace imutrack::web
