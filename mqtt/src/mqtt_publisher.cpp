#include "imutrack/mqtt/mqtt_publisher.hpp"

#include <mosquitto.h>

#include <chrono>
#include <mutex>
#include <stdexcept>

#include "imutrack/logs/io_error.hpp"
#include "imutrack/mqtt/broker_url.hpp"

namespace imutrack::mqtt {

namespace {

double steady_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void initialise_libmosquitto() {
  static std::once_flag once;
  std::call_once(once, [] { mosquitto_lib_init(); });
}

constexpr std::size_t kLineBytes = 1024;        // json_protocol.hpp's kMaxLineBytes
constexpr std::size_t kDeviceLineBytes = 4096;  // a DEVICE report with long paths and an error

}  // namespace

MqttPublisher::MqttPublisher(MqttConfig config)
    : config_(std::move(config)),
      estimates_(config_.queue_lines, kLineBytes),
      devices_(1, kDeviceLineBytes),
      start_s_(steady_s()) {
  BrokerUrl url;
  try {
    url = parse_broker_url(config_.url);
  } catch (const std::invalid_argument& e) {
    throw IoError("--mqtt: " + config_.url + ": " + e.what());
  }
  const std::string& prefix = config_.topic_prefix;
  if (prefix.empty() || prefix.back() == '/' ||
      mosquitto_pub_topic_check(prefix.c_str()) != MOSQ_ERR_SUCCESS) {
    throw IoError("--topic: \"" + prefix +
                  "\" is not a topic prefix (expected a/b/c: no wildcards + or #, no trailing /)");
  }
  if (config_.qos < 0 || config_.qos > 2) {
    throw IoError("--mqtt-qos: " + std::to_string(config_.qos) + " (expected 0, 1 or 2)");
  }
  if (config_.keepalive_s < 5 || config_.keepalive_s > 65535) {
    throw IoError("--mqtt-keepalive: " + std::to_string(config_.keepalive_s) +
                  " (expected 5 to 65535 seconds: libmosquitto refuses less)");
  }
  topic_attitude_ = prefix + "/attitude";
  topic_device_ = prefix + "/device";
  topic_health_ = prefix + "/health";
  topic_status_ = prefix + "/status";

  initialise_libmosquitto();
  client_ = mosquitto_new(nullptr, true, this);
  if (client_ == nullptr) throw IoError("--mqtt: cannot create an MQTT client (out of memory)");
  mosquitto_connect_callback_set(client_, &MqttPublisher::on_connect);
  mosquitto_disconnect_callback_set(client_, &MqttPublisher::on_disconnect);
  mosquitto_publish_callback_set(client_, &MqttPublisher::on_publish);
  // The broker says "offline" for a daemon that vanished without saying it (its last will).
  static constexpr char kOffline[] = "offline";
  mosquitto_will_set(client_, topic_status_.c_str(), sizeof kOffline - 1, kOffline, 1, true);
  mosquitto_reconnect_delay_set(client_, 1, 5, true);
  broker_ = url;
  // A broker that is down now is not an error: run() tries again until one answers.
  try_first_connection();
  thread_ = std::thread([this] { run(); });
}

MqttPublisher::~MqttPublisher() {
  {
    std::lock_guard lock(wake_mutex_);
    stopping_.store(true);
  }
  wake_.notify_all();
  thread_.join();
  if (connected_.load()) {
    publish_text(topic_status_, "offline", 1, true);
    // Until the broker acknowledged it (QoS 1), a second at most.
    const double until = steady_s() + 1.0;
    while (in_flight_.load() > 0 && connected_.load() && steady_s() < until) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
  mosquitto_disconnect(client_);
  if (network_started_) mosquitto_loop_stop(client_, false);
  mosquitto_destroy(client_);
}

void MqttPublisher::on_estimate(const Estimate& e, std::string_view att_line) noexcept {
  if (config_.rate_hz > 0) {
    // On a grid of the samples' own times, so that a rate the sample rate does not divide is
    // kept on average; a hundredth of a period of slack for times printed to the microsecond.
    const double period_s = 1.0 / config_.rate_hz;
    if (e.t_s < next_due_t_s_ - 0.01 * period_s) return;
    next_due_t_s_ += period_s;
    if (next_due_t_s_ <= e.t_s) next_due_t_s_ = e.t_s + period_s;
  }
  estimates_.push(att_line);
  wake_.notify_one();
}

void MqttPublisher::on_device(std::string_view device_line) noexcept {
  devices_.push(device_line);
  wake_.notify_one();
}

MqttPublisher::Counters MqttPublisher::counters() const {
  return {connects_.load(), published_.load(), estimates_.dropped() + dropped_unsent_.load()};
}

void MqttPublisher::publish_text(const std::string& topic, std::string_view text, int qos,
                                 bool retain) {
  ++in_flight_;
  const int rc = mosquitto_publish(client_, nullptr, topic.c_str(), static_cast<int>(text.size()),
                                   text.data(), qos, retain);
  if (rc != MOSQ_ERR_SUCCESS) {
    --in_flight_;
    if (topic == topic_attitude_) ++dropped_unsent_;
  } else if (topic == topic_attitude_) {
    ++published_;
  }
}

std::string MqttPublisher::health_line() const {
  const Counters c = counters();
  return "{\"class\":\"HEALTH\",\"uptime_s\":" + std::to_string(steady_s() - start_s_) +
         ",\"connects\":" + std::to_string(c.connects) +
         ",\"published\":" + std::to_string(c.published) +
         ",\"dropped\":" + std::to_string(c.dropped) +
         ",\"queued\":" + std::to_string(estimates_.size()) +
         ",\"rate_hz\":" + std::to_string(config_.rate_hz) + "}";
}

// libmosquitto's network thread reconnects a connection that was up, but not one that never
// was: until the first connection is made, it is tried here, once a second.
void MqttPublisher::try_first_connection() {
  next_first_try_s_ = steady_s() + 1.0;
  if (mosquitto_connect_async(client_, broker_.host.c_str(), broker_.port, config_.keepalive_s) !=
      MOSQ_ERR_SUCCESS) {
    return;
  }
  network_started_ = mosquitto_loop_start(client_) == MOSQ_ERR_SUCCESS;
}

// Sends what the loop queued while the broker is connected and has taken what it was given;
// otherwise the lines wait in their bounded queues.
void MqttPublisher::run() {
  // One buffer per queue: pop() swaps it with a slot, which keeps that queue's slot size.
  std::string attitude, device;
  attitude.reserve(kLineBytes);
  device.reserve(kDeviceLineBytes);
  const auto can_send = [this] {
    return connected_.load() && in_flight_.load() < static_cast<std::int64_t>(config_.queue_lines);
  };
  while (!stopping_.load()) {
    {
      std::unique_lock lock(wake_mutex_);
      wake_.wait_for(lock, std::chrono::milliseconds(500), [&] {
        return stopping_.load() || (can_send() && (estimates_.size() > 0 || devices_.size() > 0));
      });
    }
    if (stopping_.load()) break;
    if (!network_started_ && steady_s() >= next_first_try_s_) try_first_connection();
    while (can_send() && estimates_.pop(attitude)) {
      publish_text(topic_attitude_, attitude, config_.qos, false);
    }
    if (can_send() && devices_.pop(device)) {
      publish_text(topic_device_, device, 0, true);
      publish_text(topic_health_, health_line(), 0, false);
    }
  }
}

void MqttPublisher::on_connect(mosquitto*, void* self, int rc) {
  auto* p = static_cast<MqttPublisher*>(self);
  if (rc != 0) return;     // refused (protocol, identifier, authorisation): libmosquitto retries
  p->in_flight_.store(0);  // what was in flight went with the old connection
  p->connected_.store(true);
  ++p->connects_;
  p->publish_text(p->topic_status_, "online", 1, true);
  std::lock_guard lock(p->wake_mutex_);
  p->wake_.notify_all();
}

void MqttPublisher::on_disconnect(mosquitto*, void* self, int) {
  static_cast<MqttPublisher*>(self)->connected_.store(false);
}

void MqttPublisher::on_publish(mosquitto*, void* self, int) {
  auto* p = static_cast<MqttPublisher*>(self);
  if (p->in_flight_.load() > 0) --p->in_flight_;
  p->wake_.notify_one();
}

}  // namespace imutrack::mqtt
