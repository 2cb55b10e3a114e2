#include "imutrack/web/live_view.hpp"

#include <httplib.h>
#include <sys/socket.h>

#include <chrono>
#include <filesystem>
#include <stdexcept>

#include "imutrack/daemon/listen_address.hpp"
#include "imutrack/logs/io_error.hpp"
#include "imutrack/tracker/status_names.hpp"

namespace imutrack::web {

/// What one page's stream has sent.
struct PageStream {
  std::uint64_t seen_estimate = 0, seen_device = 0;  ///< LatestLine versions
  std::chrono::steady_clock::time_point last_write{};
  std::string line;    ///< the latest line, copied out of its mailbox
  std::string events;  ///< the bytes of this turn's events
};

namespace {

// The bytes of one Server-Sent Event: "event: NAME\ndata: LINE\n\n", the line without its
// newline (a protocol line is one line of JSON, so it needs no further escaping).
void append_event(std::string& out, std::string_view name, std::string_view line) {
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.remove_suffix(1);
  out.append("event: ").append(name).append("\ndata: ").append(line).append("\n\n");
}

// {"256":"at_rest",...}: the page names the status bits with the tracker's own words.
std::string status_flags_json() {
  std::string json = "{";
  for (int bit = 0; bit < 32; ++bit) {
    const std::uint32_t flag = 1u << bit;
    const std::string name = status_names(flag);
    if (name == "unknown bits") continue;
    if (json.size() > 1) json += ",";
    json += "\"" + std::to_string(flag) + "\":\"" + name + "\"";
  }
  return json + "}";
}

std::string folder_of(const std::string& file) {
  return std::filesystem::path(file).parent_path().string();
}

}  // namespace

LiveView::LiveView(LiveViewConfig config)
    : config_(std::move(config)), server_(std::make_unique<httplib::Server>()) {
  daemon::ListenAddress where;
  try {
    where = daemon::parse_listen_address(config_.address);
  } catch (const std::invalid_argument& e) {
    throw IoError("--http: " + config_.address + ": " + e.what());
  }
  if (where.kind != daemon::ListenAddress::Kind::tcp) {
    throw IoError("--http: " + config_.address + ": expected HOST:PORT (a web page needs TCP)");
  }
  const std::filesystem::path index = std::filesystem::path(config_.page_dir) / "index.html";
  if (!std::filesystem::is_regular_file(index)) {
    throw IoError("--http: the page's files are missing: no " + index.string());
  }
  if (!std::filesystem::is_regular_file(config_.three_js_path)) {
    throw IoError("--http: three.js is missing: no " + config_.three_js_path +
                  " (Debian's package libjs-three has it)");
  }

  // One thread per streaming page, and a few for the files and for refusing one page too many.
  const std::size_t threads = config_.max_pages + 4;
  server_->new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  const auto timeout = std::chrono::duration<double>(config_.write_timeout_s);
  server_->set_write_timeout(std::chrono::duration_cast<std::chrono::microseconds>(timeout));
  // SO_REUSEADDR alone: cpp-httplib's default adds SO_REUSEPORT, with which a second daemon
  // on the same port would share it silently instead of being told it is taken.
  server_->set_socket_options([](int sock) {
    const int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  server_->set_mount_point("/", config_.page_dir);
  server_->set_mount_point("/three", folder_of(config_.three_js_path));
  const std::string three_name = std::filesystem::path(config_.three_js_path).filename().string();
  server_->Get("/three.js", [three_name](const httplib::Request&, httplib::Response& res) {
    res.set_redirect("/three/" + three_name);
  });
  server_->Get("/flags.json", [](const httplib::Request&, httplib::Response& res) {
    res.set_content(status_flags_json(), "application/json");
  });
  server_->Get("/events", [this](const httplib::Request&, httplib::Response& res) {
    if (streams_.fetch_add(1) >= config_.max_pages) {
      streams_.fetch_sub(1);
      res.status = 503;
      res.set_content("too many pages open (--http-max-pages)\n", "text/plain");
      return;
    }
    res.set_header("Cache-Control", "no-store");
    auto page = std::make_shared<PageStream>();
    res.set_chunked_content_provider(
        "text/event-stream",
        [this, page](std::size_t, httplib::DataSink& sink) { return stream_events(sink, *page); },
        [this](bool) { streams_.fetch_sub(1); });
  });

  const int port = std::stoi(where.port);
  const int bound = port == 0 ? server_->bind_to_any_port(where.host)
                              : (server_->bind_to_port(where.host, port) ? port : -1);
  if (bound < 0) {
    throw IoError("--http: cannot listen on " + config_.address +
                  " (in use, or not an address of this machine)");
  }
  const bool v6 = where.host.find(':') != std::string::npos;
  url_ = "http://" + (v6 ? "[" + where.host + "]" : where.host) + ":" + std::to_string(bound) + "/";
  thread_ = std::thread([this] { server_->listen_after_bind(); });
  // Until the server runs, its stop() would do nothing and the destructor wait forever.
  while (!server_->is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

LiveView::~LiveView() {
  {
    std::lock_guard lock(wake_mutex_);
    stopping_.store(true);
  }
  wake_.notify_all();
  server_->stop();
  if (thread_.joinable()) thread_.join();
}

void LiveView::on_estimate(const Estimate&, std::string_view att_line) noexcept {
  estimate_.put(att_line);
}

void LiveView::on_device(std::string_view device_line) noexcept {
  device_.put(device_line);
}

// Called by cpp-httplib for as long as it returns true: each call sends what is new, then waits
// one display period (or until the view stops).
bool LiveView::stream_events(httplib::DataSink& sink, PageStream& page) {
  if (stopping_.load()) return false;
  const auto now = std::chrono::steady_clock::now();
  page.events.clear();
  if (page.last_write == std::chrono::steady_clock::time_point{}) page.events = "retry: 1000\n\n";
  const std::uint64_t device_version = device_.take_if_newer(page.seen_device, page.line);
  if (device_version != page.seen_device) append_event(page.events, "device", page.line);
  page.seen_device = device_version;
  const std::uint64_t estimate_version = estimate_.take_if_newer(page.seen_estimate, page.line);
  if (estimate_version != page.seen_estimate) append_event(page.events, "att", page.line);
  page.seen_estimate = estimate_version;
  // A comment once a second when there is nothing else: the stream stays open through proxies
  // and a gone page is noticed, even while the daemon has no device.
  if (page.events.empty() && now - page.last_write >= std::chrono::seconds(1)) {
    page.events = ":\n\n";
  }
  if (!page.events.empty()) {
    if (!sink.write(page.events.data(), page.events.size())) return false;
    page.last_write = now;
  }

  std::unique_lock lock(wake_mutex_);
  wake_.wait_for(lock, std::chrono::duration<double>(1.0 / config_.rate_hz),
                 [this] { return stopping_.load(); });
  return !stopping_.load();
}

}  // namespace imutrack::web
