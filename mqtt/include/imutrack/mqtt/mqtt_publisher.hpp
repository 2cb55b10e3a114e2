// The daemon's estimates on an MQTT broker, for fleets: `imutrack run --mqtt mqtt://HOST[:PORT]
// --topic PREFIX` publishes (libmosquitto, Debian's)
//   PREFIX/attitude  the protocol's ATT lines (docs/protocol.md), at most rate_hz a second,
//                    decimated on the samples' own times
//   PREFIX/device    the DEVICE report once a second, retained: device, rate, decoder counters,
//                    clients, recordings
//   PREFIX/health    the publisher's own state once a second: uptime, connects, published and
//                    dropped estimates, queue
//   PREFIX/status    "online", retained, on each connect; "offline", retained, when the daemon
//                    stops or (the broker's last will) when it vanishes
// The broker may be down at start, go away, refuse the connection, send a malformed packet and
// come back: every failure is logged (once while it lasts) and the connection tried again after a
// back-off of 1 s doubling to 5 s, and the publisher starts again with what it queued. Its own
// thread drives libmosquitto's connection (libmosquitto's thread stops for good on a protocol
// error). The daemon's loop only pushes
// lines into a bounded LineQueue that drops its oldest, so a lost or slow broker never slows the
// loop or its other clients; the estimates the broker has not taken yet are bounded too
// (queue_lines), so libmosquitto's own buffers cannot grow without end.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <string>
#include <thread>

#include "imutrack/daemon/live_sink.hpp"
#include "imutrack/mqtt/broker_url.hpp"
#include "imutrack/mqtt/line_queue.hpp"

struct mosquitto;

namespace imutrack::mqtt {

struct MqttConfig {
  std::string url = "mqtt://127.0.0.1:1883";  ///< the broker (broker_url.hpp)
  std::string topic_prefix = "imutrack";      ///< topics are PREFIX/attitude, ... (no wildcards)
  double rate_hz = 10.0;  ///< most attitude messages a second; 0: every estimate
  int qos = 0;            ///< of the attitude messages (0, 1 or 2); status is always QoS 1
  /// Estimates held for the broker (queued, or handed to libmosquitto and not yet sent); past
  /// that the oldest are dropped. 256 is 25 s at 10 Hz, 2.5 s at 100 Hz.
  std::size_t queue_lines = 256;
  /// MQTT keep-alive, s (5 to 65535): the broker declares a daemon that vanished gone (its last
  /// will) after 1.5 times this without a packet.
  int keepalive_s = 10;
};

class MqttPublisher final : public daemon::LiveSink {
 public:
  /// Starts connecting (the broker need not be up). Throws IoError for a URL or topic that
  /// cannot work.
  explicit MqttPublisher(MqttConfig config);
  /// Publishes "offline" (waiting up to a second for the broker to take it) and disconnects.
  ~MqttPublisher() override;

  void on_estimate(const Estimate& estimate, std::string_view att_line) noexcept override;
  void on_device(std::string_view device_line) noexcept override;

  struct Counters {
    std::uint64_t connects = 0;   ///< successful connections to the broker
    std::uint64_t published = 0;  ///< attitude messages handed to the broker's connection
    std::uint64_t dropped = 0;    ///< attitude messages dropped (queue full while slow or down)
  };
  Counters counters() const;
  bool connected() const { return connected_.load(); }

 private:
  void run();  ///< the publishing thread
  void wake() noexcept;
  void try_to_connect();
  void lose_connection(const std::string& why);
  int service_connection(int timeout_ms);
  std::string error_text(int rc);
  void say_offline();
  void publish_text(const std::string& topic, std::string_view text, int qos, bool retain);
  std::string health_line() const;
  static void on_connect(mosquitto*, void* self, int rc);
  static void on_disconnect(mosquitto*, void* self, int rc);
  static void on_publish(mosquitto*, void* self, int mid);

  MqttConfig config_;
  std::string topic_attitude_, topic_device_, topic_health_, topic_status_;
  mosquitto* client_ = nullptr;
  BrokerUrl broker_;
  static constexpr double kFirstBackoff_s = 1.0;
  static constexpr double kLongestBackoff_s = 5.0;
  // The connection's state: the publishing thread's alone.
  bool socket_open_ = false;  ///< connecting or connected
  double next_try_s_ = 0.0;   ///< steady clock
  double backoff_s_ = kFirstBackoff_s;
  int refused_ = 0;         ///< the CONNACK code of a refusal, until the loop has said it
  std::string last_error_;  ///< logged once while it repeats
  LineQueue estimates_;
  LineQueue devices_;             ///< the newest DEVICE line (one slot)
  double next_due_t_s_ = -1e300;  ///< sample time of the next estimate to publish (loop only)
  double start_s_ = 0.0;          ///< steady clock at construction, for uptime
  std::atomic<bool> connected_{false};
  std::atomic<std::int64_t> in_flight_{0};  ///< handed to libmosquitto, not yet written
  std::atomic<std::uint64_t> connects_{0}, published_{0}, dropped_unsent_{0};
  std::atomic<bool> stopping_{false};
  int wake_fd_ = -1;  ///< eventfd: queued lines or stopping wake the publishing thread
  std::thread thread_;
};

}  // namespace imutrack::mqtt
