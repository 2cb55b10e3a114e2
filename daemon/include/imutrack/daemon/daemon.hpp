// The daemon: serial device → decoder → tracker → stream server and recorders, in one poll()
// loop. It owns the device the way gpsd does, and survives what real devices do:
//   * unplugging: the status says disconnected, the port is reopened with backoff (capped at
//     reconnect_max_s) on the same path or USB identity, and the first estimate after it is
//     flagged `resumed`;
//   * line noise: the decoder resynchronises and counts;
//   * slow clients: their bounded buffers drop the oldest lines.
// What the tracker learned about the sensor is kept across runs when a state file is given
// (DaemonConfig::state_path). Recordings are flushed at least once a second and on exit, and
// reopened on request (SIGHUP, for logrotate); a reopen or restart never truncates one (see
// Recorder). stop() and reopen_recordings() may be called from a signal handler. There is no
// allocation and no logging per sample.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "imutrack/daemon/bias_request.hpp"
#include "imutrack/daemon/daemon_config.hpp"
#include "imutrack/daemon/device_connection.hpp"
#include "imutrack/daemon/json_protocol.hpp"
#include "imutrack/daemon/live_sink.hpp"
#include "imutrack/daemon/rate_meter.hpp"
#include "imutrack/daemon/recorder.hpp"
#include "imutrack/daemon/service_manager.hpp"
#include "imutrack/daemon/stream_health.hpp"
#include "imutrack/daemon/stream_server.hpp"
#include "imutrack/drivers/protocols/decoder.hpp"
#include "imutrack/drivers/protocols/protocol_guess.hpp"
#include "imutrack/drivers/serial/byte_source.hpp"
#include "imutrack/drivers/timing/clockless_timing.hpp"
#include "imutrack/drivers/timing/device_timeline.hpp"
#include "imutrack/tracker/tracker.hpp"

namespace imutrack::daemon {

class Daemon final : private SampleSink {
 public:
  /// Opens the listening socket and the recordings. The device is opened by run(), and reopened
  /// as often as needed. Throws IoError (address in use, unwritable recording).
  explicit Daemon(DaemonConfig config);
  ~Daemon() override;

  /// Runs until stop(). Returns 0, or 1 when the device was held by another process at start.
  int run();
  /// Async-signal-safe: makes run() return after flushing and closing everything.
  void stop();
  /// Async-signal-safe: reopens the recordings at their paths (after logrotate moved them).
  void reopen_recordings();

  const std::string& listen_address() const { return server_->bound_address(); }

  /// Feeds a sink (the web view, the MQTT publisher) every estimate and the device report, from
  /// the next run() on. Call before run(); the sink must outlive it.
  void add_live_sink(LiveSink& sink) { sinks_.push_back(&sink); }

  /// Answers one request line of a client: queues the reply on it (or, for ?BIAS, registers it
  /// for the answer to come). Total: any bytes, any length, never throws. The loop calls it for
  /// every line the server receives; public so the fuzzer can drive the whole path.
  void handle_request(ClientConnection& client, std::string_view line);

 private:
  void on_sample(const DeviceSample& s) override;  ///< a sample, timed (see ClocklessTiming)
  void open_device();
  void close_device(const char* why);
  void read_device();
  std::string device_report() const;
  Reply timing_report() const;
  void warn_about_stream(double now);  ///< once a flush interval: StreamHealth's warnings
  void flush_recordings();
  Recorder::Metadata recording_metadata() const;
  void answer_bias(const BiasEstimate& estimate);
  void start_from_saved_state();  ///< config_.state_path, when it exists and fits
  void save_state();
  void broadcast();
  void report_device_to_sinks();

  DaemonConfig config_;
  std::unique_ptr<StreamServer> server_;
  std::vector<LiveSink*> sinks_;
  DeviceConnection device_;  ///< the port and its decoder, with the schedule of reopening it
  ClocklessTiming timing_;   ///< times for a device without a clock, from the bytes' arrivals
  TimeSource last_time_source_ = TimeSource::device;
  Tracker tracker_;
  std::unique_ptr<Recorder> recorder_;
  ServiceManager service_;  ///< readiness and watchdog under systemd (nothing outside it)
  int wake_fd_ = -1;
  std::atomic<bool> stop_{false};
  int exit_status_ = 0;
  std::atomic<bool> reopen_{false};

  std::vector<std::uint8_t> chunk_;
  char line_[1024];
  Estimate latest_;
  bool have_estimate_ = false;
  Eigen::Quaterniond tare_inverse_ = Eigen::Quaterniond::Identity();
  /// The device's times made continuous (a clock reset or jump re-bases them, see there).
  DeviceTimeline timeline_;
  double chunk_arrival_s_ = 0.0;  ///< when the chunk being decoded arrived, host monotonic s
  std::uint64_t discontinuities_logged_ = 0;  ///< the timeline's count at the last warning
  std::uint64_t samples_ = 0;
  std::uint64_t out_of_order_ = 0;  ///< left out: a device time a little behind the previous
  StreamHealth health_;
  RateMeter rate_;  ///< the rate ?DEVICE reports
  double last_flush_s_ = 0.0;
  /// ?BIAS; the clients waiting for its answer are flagged (ClientConnection::waiting_for_bias).
  BiasRequest bias_;
};

}  // namespace imutrack::daemon
