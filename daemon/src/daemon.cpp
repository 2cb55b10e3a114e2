#include "imutrack/daemon/daemon.hpp"

#include <spdlog/spdlog.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "imutrack/daemon/json_protocol.hpp"
#include "imutrack/daemon/state_file.hpp"
#include "imutrack/drivers/serial/serial_port.hpp"
#include "imutrack/logs/io_error.hpp"
#include "imutrack/logs/option_error.hpp"
#include "imutrack/logs/output_file.hpp"
#include "imutrack/tracker/learned_sensor.hpp"

namespace imutrack::daemon {

namespace {

Reply json_vector(const Eigen::Vector3d& v) {
  return Reply::array({v.x(), v.y(), v.z()});
}

// The path a device spec names now: a usb:VID:PID identity resolved, if its adapter is there.
std::string device_path(const std::string& spec) {
  try {
    return serial_port_path(spec);
  } catch (const IoError&) {
    return spec;
  }
}

}  // namespace

Daemon::Daemon(DaemonConfig config)
    : config_(std::move(config)),
      device_(config_),
      tracker_(config_.tracker),
      chunk_(4096),
      bias_(config_.bias_rest_s, config_.bias_rest_max_stddev_rad_s) {
  if (!make_decoder(config_.protocol, config_.protocol_options)) {
    throw OptionError("protocol", "unknown protocol \"" + config_.protocol + "\"");
  }
  server_ = config_.listen_fd >= 0
                ? std::make_unique<StreamServer>(config_.listen_fd, config_.max_clients)
                : std::make_unique<StreamServer>(config_.listen, config_.max_clients,
                                                 config_.socket_mode);
  server_->set_stall_limit(config_.client_stall_s);
  wake_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  recorder_ =
      std::make_unique<Recorder>(config_.record_path, config_.capture_path, recording_metadata());
  if (!config_.state_path.empty()) start_from_saved_state();
  spdlog::info("listening on {}", server_->bound_address());
}

void Daemon::start_from_saved_state() {
  // Writable now, not only at stop: a temporary beside the path, abandoned.
  { OutputFile writable(config_.state_path, OutputMode::replace); }
  if (::access(config_.state_path.c_str(), F_OK) != 0) {
    spdlog::info("state: {} does not exist yet; it is written at stop", config_.state_path);
    return;
  }
  const SavedState saved = read_state_file(config_.state_path);
  if (const std::string why = why_not_for(saved, config_); !why.empty()) {
    spdlog::warn("state: {} not used, {}; learning afresh (it is replaced at stop)",
                 config_.state_path, why);
    return;
  }
  start_from(tracker_, saved.learned);
  const Eigen::Vector3d& b = saved.learned.gyro_bias_rad_s;
  spdlog::info(
      "state: starting from {} (saved {} after {} samples): gyro bias {:.6f},{:.6f},{:.6f} "
      "rad/s",
      config_.state_path, saved.saved_utc, saved.samples, b.x(), b.y(), b.z());
}

void Daemon::save_state() {
  if (!tracker_.started()) return;  // nothing learned: a file from an earlier run stays
  try {
    write_state_file(config_.state_path, state_to_save(config_, tracker_.state()));
    spdlog::info("state: saved to {}", config_.state_path);
  } catch (const IoError& e) {
    spdlog::error("state: {}", e.what());
    exit_status_ = 1;
  }
}

Recorder::Metadata Daemon::recording_metadata() const {
  Recorder::Metadata m{
      {"device", config_.device},
      {"protocol", config_.protocol},
      {"baud", std::to_string(config_.baud)},
      {"calibration", config_.calibration_path.empty() ? "none" : config_.calibration_path}};
  // A capture replays with the bytes' bounds only if a UART paced them (FileByteSource).
  if (!bytes_paced_by_baud(device_path(config_.device))) m.emplace_back("bytes_paced", "no");
  // A field in no physical unit is said so: mx,my,mz are µT otherwise.
  const auto decoder = make_decoder(config_.protocol, config_.protocol_options);
  if (decoder->mag_unit() != "uT") m.emplace_back("mag_unit", std::string(decoder->mag_unit()));
  return m;
}

Daemon::~Daemon() {
  if (wake_fd_ >= 0) ::close(wake_fd_);
}

void Daemon::stop() {
  stop_.store(true);
  const std::uint64_t one = 1;
  [[maybe_unused]] const ssize_t n = ::write(wake_fd_, &one, sizeof one);
}

void Daemon::reopen_recordings() {
  reopen_.store(true);
  const std::uint64_t one = 1;
  [[maybe_unused]] const ssize_t n = ::write(wake_fd_, &one, sizeof one);
}

void Daemon::flush_recordings() {
  try {
    recorder_->flush();
  } catch (const IoError& e) {
    spdlog::error("{}", e.what());
  }
}

void Daemon::open_device() {
  const double now = host_monotonic_s();
  try {
    device_.open();
  } catch (const IoError& e) {
    if (dynamic_cast<const SerialPortBusy*>(&e) && !device_.schedule().ever_connected()) {
      // Another daemon (or a terminal program) reads this port: two readers would each get
      // part of the bytes. At start that is a mistake to stop on; after a replug, wait for it.
      spdlog::error("{}", e.what());
      exit_status_ = 1;
      stop_.store(true);
      return;
    }
    if (device_.schedule().failed(now, e.what())) spdlog::warn("{} (retrying)", e.what());
    return;
  }
  spdlog::info("device connected: {}", device_.port().describe());
  timing_.set_line_rate(device_.port().line_rate_baud());
  health_.connected(now, tracker_.counters());
  timeline_.restart();
  if (device_.schedule().connected()) tracker_.resume();
  report_device_to_sinks();
}

void Daemon::close_device(const char* why) {
  spdlog::warn("device {}: {}; reconnecting", config_.device, why);
  device_.close(host_monotonic_s());
  report_device_to_sinks();
}

void Daemon::read_device() {
  const ReadResult r = device_.port().read(chunk_, 0.0);
  if (r.status == ReadResult::data) {
    const std::span<const std::uint8_t> bytes(chunk_.data(), r.bytes);
    recorder_->record_bytes(bytes, r.host_time_s);
    device_.note_bytes(bytes, r.host_time_s);
    chunk_arrival_s_ = r.host_time_s;
    timing_.feed(device_.decoder(), bytes, r.host_time_s, *this);
  } else if (r.status == ReadResult::gone) {
    close_device("went away");
  } else if (r.status == ReadResult::error) {
    close_device(r.message.c_str());
  }
}

void Daemon::on_sample(const DeviceSample& s) {
  if (!s.has_gyro) return;
  last_time_source_ = s.imu.time_source;
  device_.note_sample();
  // Host-timed samples (ClocklessTiming) are their own arrivals.
  const double arrival_s = s.imu.time_source == TimeSource::host ? s.imu.t_s : chunk_arrival_s_;
  const DeviceTimeline::Placed placed = timeline_.place(s.imu.t_s, arrival_s);
  if (placed.placement == DeviceTimeline::Placement::dropped) {
    ++out_of_order_;
    return;
  }
  if (placed.placement == DeviceTimeline::Placement::restarted) tracker_.resume();
  ImuSample sample = s.imu;
  sample.t_s = placed.t_s;
  // A recording's times increase (a log that did not could not be read back): a sample with no
  // time to place it at (the stream's first ones, before a finite one) is the tracker's to
  // refuse, and not recorded.
  if (placed.placement != DeviceTimeline::Placement::unplaced) recorder_->record_sample(sample);

  const Estimate& e = tracker_.update(sample);
  if (placed.placement != DeviceTimeline::Placement::unplaced) recorder_->record_estimate(e);
  if (e.status & kStatusRejected) return;
  ++samples_;
  latest_ = e;
  latest_.q = tare_inverse_ * e.q;
  if (placed.placement == DeviceTimeline::Placement::rebased ||
      placed.placement == DeviceTimeline::Placement::restarted) {
    latest_.status |= kStatusTimeRebased;
  }
  have_estimate_ = true;

  rate_.add(host_monotonic_s());
  if (bias_.running()) {
    if (const auto estimate = bias_.add(sample)) answer_bias(*estimate);
  }
  broadcast();
}

void Daemon::broadcast() {
  const std::size_t n = format_estimate(line_, "ATT", latest_);
  const std::string_view line(line_, n);
  for (auto& c : server_->clients()) {
    if (!c->watching || latest_.t_s < c->next_due_t_s) continue;
    c->enqueue(line);
    c->next_due_t_s = c->watch_interval_s > 0 ? latest_.t_s + c->watch_interval_s : -1e300;
  }
  for (LiveSink* sink : sinks_) sink->on_estimate(latest_, line);
}

void Daemon::report_device_to_sinks() {
  if (sinks_.empty()) return;
  const std::string line = device_report();
  for (LiveSink* sink : sinks_) sink->on_device(line);
}

void Daemon::answer_bias(const BiasEstimate& estimate) {
  if (estimate.still) tracker_.set_gyro_bias(estimate.mean_rad_s);
  Reply reply{{"class", "BIAS"},
              {"applied", estimate.still},
              {"bias", json_vector(estimate.mean_rad_s)},
              {"stddev", json_vector(estimate.stddev_rad_s)},
              {"samples", estimate.samples}};
  if (!estimate.still) reply["message"] = estimate.refusal;
  const std::string line = to_line(reply);
  for (auto& c : server_->clients()) {
    if (c->waiting_for_bias) c->enqueue(line);
    c->waiting_for_bias = false;
  }
  spdlog::info("gyro bias re-estimate: {}", line.substr(0, line.size() - 1));
}

Reply Daemon::timing_report() const {
  const SampleClock& clock = timing_.clock();
  return {{"from", last_time_source_ == TimeSource::device ? "device clock" : "arrivals"},
          {"period_s", clock.period_s()},
          {"by_bytes", timing_.times_by_bytes()},
          {"missing_periods", clock.counters().missing_periods},
          {"pauses", clock.counters().pauses},
          {"late_reads", clock.counters().late_reads},
          {"discontinuities", timeline_.discontinuities()},
          {"last_discontinuity_s", timeline_.last_discontinuity_s()}};
}

std::string Daemon::device_report() const {
  const DecoderCounters c = device_.counters();
  const TrackerCounters& t = tracker_.counters();
  Reply r{{"class", "DEVICE"},
          {"path", config_.device},
          {"protocol", config_.protocol},
          {"connected", device_.is_open()},
          {"backend", device_.is_open() ? device_.port().describe() : ""},
          {"rate_hz", rate_.rate_hz()},
          {"samples", samples_},
          {"reconnects", device_.schedule().reconnects()},
          {"out_of_order", out_of_order_},
          {"decoder",
           {{"frames", c.frames},
            {"checksum_errors", c.checksum_errors},
            {"bytes_skipped", c.bytes_skipped},
            {"unknown_messages", c.unknown_messages},
            {"truncated_frames", c.truncated_frames}}},
          {"tracker",
           {{"mode", tracking_mode_name(tracker_.mode())},
            {"rejected_non_finite", t.rejected_non_finite},
            {"rejected_implausible", t.rejected_implausible},
            {"state_restorations", t.state_restorations},
            {"rejected_time", t.rejected_time},
            {"gaps", t.gaps}}},
          {"clients", server_->clients().size()},
          {"refused_clients", server_->refused_clients()},
          {"stalled_clients", server_->stalled_clients()},
          {"dropped_lines", server_->dropped_lines()},
          {"recording", recorder_->report()},
          {"timing", timing_report()}};
  const std::string& open_error = device_.schedule().last_error();
  if (!open_error.empty()) r["error"] = open_error;
  return to_line(r);
}

void Daemon::handle_request(ClientConnection& client, std::string_view line) {
  std::string error;
  const auto request = parse_request(line, error);
  if (!request) {
    client.enqueue(format_error(error));
    return;
  }
  switch (request->kind) {
    case Request::watch: {
      client.watching = request->watch_enable;
      client.watch_interval_s = request->watch_rate_hz > 0 ? 1.0 / request->watch_rate_hz : 0.0;
      client.next_due_t_s = -1e300;
      client.enqueue(to_line({{"class", "WATCH"},
                              {"enable", request->watch_enable},
                              {"rate", request->watch_rate_hz}}));
      break;
    }
    case Request::poll:
      if (have_estimate_) {
        client.enqueue(std::string_view(line_, format_estimate(line_, "POLL", latest_)));
      } else {
        client.enqueue(
            to_line({{"class", "POLL"}, {"time", nullptr}, {"message", "no estimate yet"}}));
      }
      break;
    case Request::device:
      client.enqueue(device_report());
      break;
    case Request::tare: {
      tare_inverse_ = tracker_.estimate().q.conjugate();
      latest_.q = tare_inverse_ * tracker_.estimate().q;  // a ?POLL now already sees the tare
      const Eigen::Quaterniond& r = tracker_.estimate().q;
      client.enqueue(
          to_line({{"class", "TARE"}, {"reference", Reply::array({r.w(), r.x(), r.y(), r.z()})}}));
      break;
    }
    case Request::bias:
      bias_.ask();
      client.waiting_for_bias = true;  // answered once, however often asked; gone with the client
      break;
  }
}

void Daemon::warn_about_stream(double now) {
  const DecoderCounters& decoded = device_.decoder().counters();
  const std::string warning = health_.check(
      now, {device_.bytes(), decoded, device_.samples(), tracker_.counters()}, config_.protocol);
  const bool decoding = decoded.frames > 0;
  if (!warning.empty()) {
    std::string hint;
    const std::string looks_like =
        decoding ? std::string() : device_.sniffed_protocol(config_.flush_interval_s);
    if (!looks_like.empty()) {
      hint = " The bytes look like " + looks_like + " (`imutrack probe " + config_.device +
             "` tells more).";
    }
    spdlog::warn("{}: {}{}", config_.device, warning, hint);
  }
  // Once decoding, or once the warning is said, the sniffer's decoders are no longer needed.
  if (decoding || !warning.empty()) device_.stop_sniffing();
  if (timeline_.discontinuities() != discontinuities_logged_) {
    spdlog::warn(
        "{}: the device's time jumped {} times since the last report (the last by {} s): "
        "re-based, the estimate goes on (?DEVICE timing)",
        config_.device, timeline_.discontinuities() - discontinuities_logged_,
        timeline_.last_discontinuity_s());
    discontinuities_logged_ = timeline_.discontinuities();
  }
}

int Daemon::run() {
  spdlog::info("opening {} ({} at {} baud)", config_.device, config_.protocol, config_.baud);
  last_flush_s_ = host_monotonic_s();
  rate_.start(last_flush_s_);
  // Listening and recording: what Type=notify waits for (the device may come later).
  service_.ready("listening on " + server_->bound_address() + ", device " + config_.device);
  std::vector<pollfd> fds;
  while (!stop_.load()) {
    double now = host_monotonic_s();
    service_.keep_alive(now);
    if (!device_.is_open() && device_.schedule().due(now)) open_device();
    if (reopen_.exchange(false)) {
      try {
        recorder_->reopen();
        spdlog::info("recordings reopened: {}", recorder_->report().dump());
      } catch (const IoError& e) {
        spdlog::error("reopening recordings: {}", e.what());
      }
    }
    fds.clear();
    fds.push_back({wake_fd_, POLLIN, 0});
    const bool polling_device = device_.poll_fd() >= 0;
    if (polling_device) fds.push_back({device_.poll_fd(), POLLIN, 0});
    const std::size_t server_first = fds.size();
    server_->add_pollfds(fds);
    double wait_s = config_.flush_interval_s - (now - last_flush_s_);
    if (!device_.is_open()) wait_s = std::min(wait_s, device_.schedule().next_attempt_s() - now);
    wait_s = std::min(wait_s, service_.longest_sleep_s());
    const int timeout_ms = static_cast<int>(std::clamp(wait_s, 0.0, 0.2) * 1000) + 1;
    if (::poll(fds.data(), fds.size(), timeout_ms) < 0 && errno != EINTR) {
      spdlog::error("poll failed: {}", std::strerror(errno));
      break;
    }
    if (fds[0].revents & POLLIN) {
      std::uint64_t ignored;
      [[maybe_unused]] const ssize_t n = ::read(wake_fd_, &ignored, sizeof ignored);
    }
    if (polling_device && fds[1].revents) read_device();
    server_->handle(fds, server_first, [this](ClientConnection& c, std::string_view line) {
      handle_request(c, line);
    });
    server_->flush_clients();  // estimates queued by this round's samples, sent now
    now = host_monotonic_s();
    if (now - last_flush_s_ >= config_.flush_interval_s) {
      flush_recordings();
      last_flush_s_ = now;
      if (device_.is_open()) warn_about_stream(now);
      report_device_to_sinks();
    }
  }
  service_.stopping();
  flush_recordings();
  if (!config_.state_path.empty()) save_state();
  spdlog::info("stopped: {} samples, {} reconnects", samples_, device_.schedule().reconnects());
  return exit_status_;
}

}  // namespace imutrack::daemon
