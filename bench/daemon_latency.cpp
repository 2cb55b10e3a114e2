// Measured run of the daemon, the way a device and a client see it: MIP frames are written into
// a pty at a fixed rate and the daemon (termios backend, its real loop) streams ATT lines to a TCP
// client. Reports:
//   * latency from the write() of a frame to the receipt of its ATT line: p50, p99, max;
//   * the daemon thread's CPU time per second of wall time;
//   * the highest rate at which every sample arrives;
//   * the same at 1 kHz with the web view (a page streaming at 30 Hz) and MQTT (100 Hz, to a
//     mosquitto the benchmark starts on loopback, when /usr/sbin/mosquitto is there) on: the
//     loop's latency and CPU, and the CPU of the sinks' own threads (HTTP, libmosquitto, the
//     publisher).
//   build/bench/daemon_latency [seconds at 1 kHz, default 5]
#include <fcntl.h>
#include <pthread.h>
#include <spdlog/spdlog.h>
#include <stdlib.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "imutrack/daemon/daemon.hpp"
#include "imutrack/daemon/protocol_client.hpp"
#include "imutrack/drivers/protocols/encoder.hpp"
#include "imutrack/drivers/serial/byte_source.hpp"
#include "imutrack/mqtt/mqtt_publisher.hpp"
#include "imutrack/web/live_view.hpp"
#include "support/mosquitto_broker.hpp"
// After Eigen: <resolv.h>'s `_res` macro breaks Eigen's headers included after it.
#include <httplib.h>

namespace {

struct RunResult {
  std::vector<double> latency_s;  // per received sample
  std::size_t sent = 0, received = 0;
  double daemon_cpu_s = 0, wall_s = 0;
  double sinks_cpu_s = 0;  // the process less the daemon's loop and the benchmark's own threads
  std::size_t page_bytes = 0;
  std::uint64_t mqtt_published = 0;
};

// What else the daemon feeds besides its TCP client.
struct Sinks {
  bool web = false;
  std::string mqtt_url;  // empty: no MQTT
};

double process_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

double thread_cpu_s(pthread_t t) {
  clockid_t id;
  pthread_getcpuclockid(t, &id);
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

RunResult run_at(double rate_hz, double seconds, const Sinks& sinks = {}) {
  const int master = posix_openpt(O_RDWR | O_NOCTTY);
  grantpt(master);
  unlockpt(master);
  const std::string slave = ptsname(master);
  termios t{};
  const int hold = ::open(slave.c_str(), O_RDWR | O_NOCTTY);
  tcgetattr(hold, &t);
  cfmakeraw(&t);
  tcsetattr(hold, TCSANOW, &t);

  imutrack::daemon::DaemonConfig config;
  config.device = slave;
  config.protocol = "mip";
  config.listen = "127.0.0.1:0";
  imutrack::daemon::Daemon daemon(config);
  std::unique_ptr<imutrack::web::LiveView> view;
  std::unique_ptr<imutrack::mqtt::MqttPublisher> publisher;
  if (sinks.web) {
    imutrack::web::LiveViewConfig v;
    v.address = "127.0.0.1:0";
    v.page_dir = std::string(IMUTRACK_SOURCE_DIR) + "/web/page";
    v.three_js_path = IMUTRACK_THREE_JS;
    view = std::make_unique<imutrack::web::LiveView>(v);
    daemon.add_live_sink(*view);
  }
  if (!sinks.mqtt_url.empty()) {
    imutrack::mqtt::MqttConfig m;
    m.url = sinks.mqtt_url;
    m.topic_prefix = "bench";
    m.rate_hz = 100.0;
    publisher = std::make_unique<imutrack::mqtt::MqttPublisher>(m);
    daemon.add_live_sink(*publisher);
  }
  std::thread server([&] { daemon.run(); });
  imutrack::daemon::ProtocolClient client(daemon.listen_address());
  client.line();
  client.send("?WATCH={\"enable\":true};\n");
  client.line();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the daemon has opened the pty

  const auto n = static_cast<std::size_t>(rate_hz * seconds);
  std::vector<double> sent_at(n, 0.0);
  RunResult r;
  r.sent = n;
  std::atomic<bool> done{false};
  std::thread reader([&] {
    while (!done.load() || r.received < n) {
      const std::string line = client.line(0.5);
      if (line.empty()) {
        if (done.load()) break;
        continue;
      }
      const double now = imutrack::host_monotonic_s();
      const auto p = line.find("\"seq\":");
      if (p == std::string::npos) continue;
      const std::size_t seq = std::strtoull(line.c_str() + p + 6, nullptr, 10);
      if (seq < n) r.latency_s.push_back(now - sent_at[seq]);
      ++r.received;
    }
  });
  // A browser's page: the event stream read as it comes.
  std::atomic<bool> page_done{false};
  std::thread page;
  if (view) {
    const int port = std::stoi(view->url().substr(view->url().rfind(':') + 1));
    page = std::thread([&, port] {
      httplib::Client browser("127.0.0.1", port);
      browser.Get("/events", [&](const char*, std::size_t bytes) {
        r.page_bytes += bytes;
        return !page_done.load();
      });
    });
  }
  auto encoder = imutrack::make_encoder("mip");
  std::vector<std::uint8_t> bytes;
  const double start = imutrack::host_monotonic_s();
  const double cpu0 = thread_cpu_s(server.native_handle());
  const double process0 = process_cpu_s(), writer0 = thread_cpu_s(pthread_self());
  const double reader0 = thread_cpu_s(reader.native_handle());
  const double page0 = view ? thread_cpu_s(page.native_handle()) : 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double due = start + static_cast<double>(k) / rate_hz;
    while (imutrack::host_monotonic_s() < due) {
      const double left = due - imutrack::host_monotonic_s();
      if (left > 2e-4) std::this_thread::sleep_for(std::chrono::duration<double>(left - 1e-4));
    }
    imutrack::ImuSample s;
    s.t_s = static_cast<double>(k) / rate_hz;
    s.gyro_rad_s = {0.1, 0.2, 0.3};
    s.accel_m_s2 = Eigen::Vector3d(0, 0, 9.81);
    bytes.clear();
    encoder->encode(s, bytes);
    sent_at[k] = imutrack::host_monotonic_s();
    [[maybe_unused]] const ssize_t w = ::write(master, bytes.data(), bytes.size());
  }
  r.wall_s = imutrack::host_monotonic_s() - start;
  r.daemon_cpu_s = thread_cpu_s(server.native_handle()) - cpu0;
  r.sinks_cpu_s = process_cpu_s() - process0 - r.daemon_cpu_s -
                  (thread_cpu_s(pthread_self()) - writer0) -
                  (thread_cpu_s(reader.native_handle()) - reader0) -
                  (view ? thread_cpu_s(page.native_handle()) - page0 : 0.0);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  done = true;
  reader.join();
  page_done = true;
  daemon.stop();
  server.join();
  if (publisher) r.mqtt_published = publisher->counters().published;
  view.reset();  // ends the page's stream
  if (page.joinable()) page.join();
  ::close(hold);
  ::close(master);
  return r;
}

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0
                   : v[std::min(v.size() - 1,
                                static_cast<std::size_t>(p * static_cast<double>(v.size())))];
}

}  // namespace

int main(int argc, char** argv) {
  spdlog::set_level(spdlog::level::warn);
  const double seconds = argc > 1 ? std::atof(argv[1]) : 5.0;
  const RunResult r = run_at(1000.0, seconds);
  std::printf("1 kHz for %.1f s: %zu of %zu samples received\n", seconds, r.received, r.sent);
  std::printf("latency write -> ATT line: p50 %.0f us, p99 %.0f us, max %.0f us\n",
              percentile(r.latency_s, 0.5) * 1e6, percentile(r.latency_s, 0.99) * 1e6,
              percentile(r.latency_s, 1.0) * 1e6);
  std::printf("daemon CPU: %.2f %% of one core\n", 100.0 * r.daemon_cpu_s / r.wall_s);
  double best = 0;
  for (double rate : {2000.0, 5000.0, 10000.0, 20000.0, 40000.0}) {
    const RunResult m = run_at(rate, 1.0);
    std::printf("%6.0f Hz: %zu of %zu received, p99 %.0f us, CPU %.1f %%\n", rate, m.received,
                m.sent, percentile(m.latency_s, 0.99) * 1e6, 100.0 * m.daemon_cpu_s / m.wall_s);
    if (m.received != m.sent) break;
    best = rate;
  }
  std::printf("highest rate sustained without loss: %.0f Hz\n", best);

  // The same 1 kHz run with the web view and MQTT on.
  Sinks sinks;
  sinks.web = true;
  std::unique_ptr<imutrack::testing::MosquittoBroker> broker;
  if (imutrack::testing::MosquittoBroker::installed()) {
    broker = std::make_unique<imutrack::testing::MosquittoBroker>();
    sinks.mqtt_url = broker->url();
  }
  const RunResult w = run_at(1000.0, seconds, sinks);
  std::printf("\n1 kHz with the web view (a page at 30 Hz)%s, %.1f s: %zu of %zu received\n",
              sinks.mqtt_url.empty() ? " (no mosquitto: without MQTT)" : " and MQTT at 100 Hz",
              seconds, w.received, w.sent);
  std::printf("latency write -> ATT line: p50 %.0f us, p99 %.0f us, max %.0f us\n",
              percentile(w.latency_s, 0.5) * 1e6, percentile(w.latency_s, 0.99) * 1e6,
              percentile(w.latency_s, 1.0) * 1e6);
  std::printf(
      "daemon CPU: %.2f %% of one core; the sinks' threads: %.2f %%; page got %zu bytes, MQTT %llu "
      "messages\n",
      100.0 * w.daemon_cpu_s / w.wall_s, 100.0 * w.sinks_cpu_s / w.wall_s, w.page_bytes,
      static_cast<unsigned long long>(w.mqtt_published));
  return 0;
}
