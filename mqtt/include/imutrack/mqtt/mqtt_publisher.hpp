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
// The broker may be down at start, go away and come back: libmosquitto reconnects (1 s, backing
// off to 5 s), and the publisher starts again with what it queued. The daemon's loop only pushes
// lines into a bounded LineQueue that drops its oldest, so a lost or slow broker never slows the
// loop or its other clients; the estimates the broker has not taken yet are bounded too
// (queue_lines), so libmosquitto's own buffers cannot grow without end.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <mutex>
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
  void try_first_connection();
  void publish_text(const std::string& topic, std::string_view text, int qos, bool retain);
  std::string health_line() const;
  static void on_connect(mosquitto*, void* self, int rc);
  static void on_disconnect(mosquitto*, void* self, int rc);
  static void on_publish(mosquitto*, void* self, int mid);

  MqttConfig config_;
  std::string topic_attitude_, topic_device_, topic_health_, topic_status_;
  mosquitto* client_ = nullptr;
  BrokerUrl broker_;
  bool network_started_ = false;  ///< libmosquitto's thread runs (publishing thread only)
  double next_first_try_s_ = 0.0;
  LineQueue estimates_;
  LineQueue devices_;             ///< the newest DEVICE line (one slot)
  double next_due_t_s_ = -1e300;  ///< sample time of the next estimate to publish (loop only)
  double start_s_ = 0.0;          ///< steady clock at construction, for uptime
  std::atomic<bool> connected_{false};
  std::atomic<std::int64_t> in_flight_{0};  ///< handed to libmosquitto, not yet written
  std::atomic<std::uint64_t> connects_{0}, published_{0}, dropped_unsent_{0};
  std::atomic<bool> stopping_{false};
  std::mutex wake_mutex_;
  std::condition_variable wake_;
  std::thread thread_;
};

}  // namespace imutrack::mqtt
