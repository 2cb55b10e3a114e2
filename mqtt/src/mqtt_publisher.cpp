#include "imutrack/mqtt/mqtt_publisher.hpp"

#include <mosquitto.h>
#include <poll.h>
#include <spdlog/spdlog.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <utility>

#include "imutrack/logs/io_error.hpp"
#include "imutrack/logs/option_error.hpp"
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
    throw OptionError("url", config_.url + ": " + e.what());
  }
  const std::string& prefix = config_.topic_prefix;
  // MQTT's rules for a topic (§4.7, §1.5.3): UTF-8 without U+0000, at most 65,535 bytes once
  // "/attitude" is added, no wildcards; a broker closes a connection that breaks them.
  if (prefix.size() > 65535 - 16 ||
      mosquitto_validate_utf8(prefix.data(), static_cast<int>(prefix.size())) != MOSQ_ERR_SUCCESS) {
    throw OptionError("topic_prefix",
                      "not valid UTF-8 of at most 65,519 bytes (MQTT topics are UTF-8 text)");
  }
  if (prefix.empty() || prefix.back() == '/' ||
      mosquitto_pub_topic_check2(prefix.data(), prefix.size()) != MOSQ_ERR_SUCCESS) {
    throw OptionError("topic_prefix",
                      "\"" + prefix +
                          "\" is not a topic prefix (expected a/b/c: no wildcards + or #, no "
                          "trailing /)");
  }
  if (config_.qos < 0 || config_.qos > 2) {
    throw OptionError("qos", std::to_string(config_.qos) + " (expected 0, 1 or 2)");
  }
  if (config_.keepalive_s < 5 || config_.keepalive_s > 65535) {
    throw OptionError("keepalive_s",
                      std::to_string(config_.keepalive_s) +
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
  broker_ = url;
  wake_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (wake_fd_ < 0) throw IoError(std::string("--mqtt: eventfd: ") + std::strerror(errno));
  // A broker that is down now is not an error: run() tries again until one answers.
  thread_ = std::thread([this] { run(); });
}

MqttPublisher::~MqttPublisher() {
  stopping_.store(true);
  wake();
  thread_.join();  // run() says "offline" and disconnects on its way out
  mosquitto_destroy(client_);
  ::close(wake_fd_);
}

void MqttPublisher::wake() noexcept {
  const std::uint64_t one = 1;
  [[maybe_unused]] const ssize_t n = ::write(wake_fd_, &one, sizeof one);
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
  wake();
}

void MqttPublisher::on_device(std::string_view device_line) noexcept {
  devices_.push(device_line);
  wake();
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

// Every connection attempt and every loss ends the same way: logged, the socket closed, and the
// next attempt after a back-off of 1 s doubling to 5 s. libmosquitto's own thread would stop for
// good on a protocol error (a malformed packet) and never try a connection that was never up, so
// this thread drives the connection itself.
void MqttPublisher::lose_connection(const std::string& why) {
  const double now = steady_s();
  if (why != last_error_) {
    spdlog::warn("MQTT {}:{}: {}; reconnecting in {} s", broker_.host, broker_.port, why,
                 backoff_s_);
  }
  last_error_ = why;
  mosquitto_disconnect(client_);
  socket_open_ = false;
  connected_.store(false);
  next_try_s_ = now + backoff_s_;
  backoff_s_ = std::min(2 * backoff_s_, kLongestBackoff_s);
}

void MqttPublisher::try_to_connect() {
  const int rc =
      mosquitto_connect_async(client_, broker_.host.c_str(), broker_.port, config_.keepalive_s);
  if (rc != MOSQ_ERR_SUCCESS) {
    lose_connection(std::string("cannot connect: ") +
                    (rc == MOSQ_ERR_ERRNO ? std::strerror(errno) : mosquitto_strerror(rc)));
    return;
  }
  socket_open_ = true;
}

// One round of the connection: waits for the socket or a wake-up, then reads, writes and keeps
// alive. Returns libmosquitto's error, or the broker's refusal.
int MqttPublisher::service_connection(int timeout_ms) {
  pollfd fds[2] = {{mosquitto_socket(client_), POLLIN, 0}, {wake_fd_, POLLIN, 0}};
  if (mosquitto_want_write(client_)) fds[0].events |= POLLOUT;
  if (::poll(fds, 2, timeout_ms) < 0 && errno != EINTR) return MOSQ_ERR_ERRNO;
  if (fds[1].revents & POLLIN) {
    std::uint64_t ignored;
    [[maybe_unused]] const ssize_t n = ::read(wake_fd_, &ignored, sizeof ignored);
  }
  int rc = MOSQ_ERR_SUCCESS;
  if (fds[0].revents & (POLLIN | POLLHUP | POLLERR)) rc = mosquitto_loop_read(client_, 1);
  if (rc == MOSQ_ERR_SUCCESS && mosquitto_want_write(client_))
    rc = mosquitto_loop_write(client_, 1);
  if (rc == MOSQ_ERR_SUCCESS) rc = mosquitto_loop_misc(client_);
  if (rc == MOSQ_ERR_SUCCESS && refused_ != 0) rc = MOSQ_ERR_CONN_REFUSED;
  return rc;
}

std::string MqttPublisher::error_text(int rc) {
  if (rc == MOSQ_ERR_CONN_REFUSED) {
    const int code = std::exchange(refused_, 0);
    return std::string("the broker refused the connection: ") + mosquitto_connack_string(code);
  }
  if (rc == MOSQ_ERR_ERRNO) return std::string("connection lost: ") + std::strerror(errno);
  return std::string("connection lost: ") + mosquitto_strerror(rc);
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
    if (!socket_open_) {
      const double wait_s = next_try_s_ - steady_s();
      if (wait_s > 0) {
        pollfd wake{wake_fd_, POLLIN, 0};
        ::poll(&wake, 1, static_cast<int>(std::min(wait_s, 0.5) * 1000) + 1);
        std::uint64_t ignored;
        if (wake.revents & POLLIN) [[maybe_unused]]
          ssize_t n = ::read(wake_fd_, &ignored, 8);
        continue;
      }
      try_to_connect();
      continue;
    }
    if (const int rc = service_connection(500); rc != MOSQ_ERR_SUCCESS) {
      lose_connection(error_text(rc));
      continue;
    }
    while (can_send() && estimates_.pop(attitude)) {
      publish_text(topic_attitude_, attitude, config_.qos, false);
    }
    if (can_send() && devices_.pop(device)) {
      publish_text(topic_device_, device, 0, true);
      publish_text(topic_health_, health_line(), 0, false);
    }
  }
  say_offline();
}

void MqttPublisher::say_offline() {
  if (!connected_.load()) return;
  publish_text(topic_status_, "offline", 1, true);
  // Until the broker acknowledged it (QoS 1), a second at most.
  const double until = steady_s() + 1.0;
  while (in_flight_.load() > 0 && connected_.load() && steady_s() < until) {
    if (service_connection(50) != MOSQ_ERR_SUCCESS) break;
  }
  mosquitto_disconnect(client_);
}

void MqttPublisher::on_connect(mosquitto*, void* self, int rc) {
  auto* p = static_cast<MqttPublisher*>(self);
  if (rc != 0) {  // refused (protocol, identifier, authorisation): the loop says so, and retries
    p->refused_ = rc;
    return;
  }
  p->in_flight_.store(0);  // what was in flight went with the old connection
  p->connected_.store(true);
  p->backoff_s_ = kFirstBackoff_s;
  if (!p->last_error_.empty()) {
    spdlog::info("MQTT {}:{}: connected again", p->broker_.host, p->broker_.port);
  }
  p->last_error_.clear();
  ++p->connects_;
  p->publish_text(p->topic_status_, "online", 1, true);
}

void MqttPublisher::on_disconnect(mosquitto*, void* self, int) {
  static_cast<MqttPublisher*>(self)->connected_.store(false);
}

void MqttPublisher::on_publish(mosquitto*, void* self, int) {
  auto* p = static_cast<MqttPublisher*>(self);
  if (p->in_flight_.load() > 0) --p->in_flight_;
}

}  // namespace imutrack::mqtt
