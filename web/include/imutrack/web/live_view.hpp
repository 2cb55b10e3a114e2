// The daemon's web page: `imutrack run --http 127.0.0.1:2949` serves a page that shows the live
// orientation as a 3D body (three.js, from Debian's libjs-three), with roll, pitch and yaw, the
// rate and bias, the status flags in words, and the device's and decoder's counters.
//
// The page's files are served from the installed share/imutrack/web (or the source tree), and
// three.js from its Debian folder: nothing comes from the internet. The estimates reach the page
// as Server-Sent Events (GET /events): "att" events carry the protocol's ATT lines at most
// `rate_hz` times a second, "device" events its DEVICE line once a second. A browser that
// connects again (after the daemon restarted, say) is told to do so within a second.
//
// The HTTP server (cpp-httplib) runs on threads of its own, one per open page. The daemon's loop
// only puts lines into LatestLine mailboxes, which never wait, so a slow or stalled browser
// skips estimates and holds up nothing; one that cannot take a write for write_timeout_s is
// dropped, and its page connects again.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "imutrack/daemon/live_sink.hpp"
#include "imutrack/web/latest_line.hpp"

namespace httplib {
class Server;
class DataSink;
}  // namespace httplib

namespace imutrack::web {

struct LiveViewConfig {
  /// HOST:PORT or [IPV6]:PORT (daemon/listen_address.hpp); loopback by default, other hosts
  /// only when given. Port 0 picks a free one.
  std::string address = "127.0.0.1:2949";
  std::string page_dir;          ///< the page's files (index.html, view.js, style.css)
  std::string three_js_path;     ///< three.min.js (Debian: /usr/share/javascript/three/)
  double rate_hz = 30.0;         ///< most "att" events a second to one page (its display rate)
  std::size_t max_pages = 16;    ///< most pages streaming at once; one more gets 503
  double write_timeout_s = 2.0;  ///< a page that takes no bytes this long is dropped, seconds
};

class LiveView final : public daemon::LiveSink {
 public:
  /// Binds the address and starts serving. Throws IoError naming the address or file that
  /// failed (port in use, no page files, no three.js).
  explicit LiveView(LiveViewConfig config);
  ~LiveView() override;

  /// "http://127.0.0.1:2949/", with the port actually bound.
  const std::string& url() const { return url_; }

  void on_estimate(const Estimate& estimate, std::string_view att_line) noexcept override;
  void on_device(std::string_view device_line) noexcept override;

  std::size_t pages_streaming() const { return streams_.load(); }
  /// Estimates the loop put while a page's thread was copying the previous one.
  std::uint64_t skipped_estimates() const { return estimate_.skipped(); }

 private:
  /// One page's event stream, until it goes or the view stops: its thread's whole life.
  bool stream_events(httplib::DataSink& sink, struct PageStream& page);

  LiveViewConfig config_;
  std::unique_ptr<httplib::Server> server_;
  std::thread thread_;
  std::string url_;
  LatestLine estimate_{1024};  ///< json_protocol.hpp's kMaxLineBytes
  LatestLine device_{4096};    ///< a DEVICE report with long paths and an error still fits
  std::atomic<std::size_t> streams_{0};
  std::atomic<bool> stopping_{false};
  std::mutex wake_mutex_;
  std::condition_variable wake_;  ///< wakes the streams when stopping
};

}  // namespace imutrack::web
