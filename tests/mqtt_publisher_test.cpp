// The MQTT publisher against a real broker: Debian's mosquitto, started by the test on a loopback
// port, with a libmosquitto subscriber checking what arrives. Several daemons publish at once;
// the broker is stopped and started again in the middle.
#include <gtest/gtest.h>
#include <mosquitto.h>
#include <netinet/in.h>
#include <signal.h>
#include <spdlog/sinks/ringbuffer_sink.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <thread>

#include "imutrack/daemon/protocol_client.hpp"
#include "imutrack/logs/io_error.hpp"
#include "imutrack/mqtt/broker_url.hpp"
#include "imutrack/mqtt/line_queue.hpp"
#include "imutrack/mqtt/mqtt_publisher.hpp"
#include "support/daemon_rig.hpp"
#include "support/mosquitto_broker.hpp"
#include "support/run_command.hpp"
#include "support/synthetic_motion.hpp"

namespace imutrack::mqtt {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;
using Broker = testing::MosquittoBroker;
using testing::free_loopback_port;

// A subscriber to PREFIX/#, keeping every message with its arrival; it reconnects and
// subscribes again after a broker restart.
class Subscriber {
 public:
  struct Message {
    std::string topic;
    json body;  ///< null for a payload that is not JSON ("online")
    std::string text;
    Clock::time_point at;
  };

  Subscriber(int port, std::string filter) : filter_(std::move(filter)) {
    mosquitto_lib_init();
    client_ = mosquitto_new(nullptr, true, this);
    mosquitto_connect_callback_set(client_, [](mosquitto* m, void* self, int rc) {
      if (rc == 0) {
        mosquitto_subscribe(m, nullptr, static_cast<Subscriber*>(self)->filter_.c_str(), 1);
      }
    });
    mosquitto_message_callback_set(client_, [](mosquitto*, void* self, const mosquitto_message* m) {
      auto* s = static_cast<Subscriber*>(self);
      const std::string text(static_cast<const char*>(m->payload),
                             static_cast<std::size_t>(m->payloadlen));
      std::lock_guard lock(s->mutex_);
      s->messages_.push_back({m->topic, json::parse(text, nullptr, false), text, Clock::now()});
    });
    mosquitto_reconnect_delay_set(client_, 1, 1, false);
    if (mosquitto_connect(client_, "127.0.0.1", port, 5) != MOSQ_ERR_SUCCESS) {
      throw std::runtime_error("subscriber cannot connect");
    }
    mosquitto_loop_start(client_);
  }
  ~Subscriber() {
    mosquitto_disconnect(client_);
    mosquitto_loop_stop(client_, false);
    mosquitto_destroy(client_);
  }
  std::vector<Message> messages() const {
    std::lock_guard lock(mutex_);
    return messages_;
  }
  /// Waits until a message on `topic` arrived after `since` satisfying `want`, or timeout.
  bool wait_for(const std::string& topic, Clock::time_point since, double timeout_s,
                const std::function<bool(const Message&)>& want = {}) const {
    const auto until = Clock::now() + std::chrono::duration<double>(timeout_s);
    while (Clock::now() < until) {
      for (const auto& m : messages()) {
        if (m.topic == topic && m.at >= since && (!want || want(m))) return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }

 private:
  std::string filter_;
  mosquitto* client_ = nullptr;
  mutable std::mutex mutex_;
  std::vector<Message> messages_;
};

// The attitude messages of one prefix that arrived in [from, to).
std::vector<json> attitudes(const std::vector<Subscriber::Message>& all, const std::string& prefix,
                            Clock::time_point from, Clock::time_point to) {
  std::vector<json> out;
  for (const auto& m : all) {
    if (m.topic == prefix + "/attitude" && m.at >= from && m.at < to) out.push_back(m.body);
  }
  return out;
}

// Every estimate on the publishing grid arrived: consecutive sample times step by the period
// (within one sample period of the emulated 100 Hz IMU).
void expect_every_estimate(const std::vector<json>& got, double rate_hz, const std::string& who) {
  ASSERT_GE(got.size(), 10u) << who;
  double worst_step = 0.0;
  for (std::size_t i = 1; i < got.size(); ++i) {
    const double step = got[i]["time"].get<double>() - got[i - 1]["time"].get<double>();
    worst_step = std::max(worst_step, step);
    EXPECT_GT(step, 0.0) << who << ": estimate " << i << " repeated or out of order";
  }
  EXPECT_LE(worst_step, 1.0 / rate_hz + 0.0105) << who << ": an estimate is missing";
}

std::vector<ImuSample> turning(double seconds) {
  const testing::ConingMotion motion{.half_cone_rad = 0.3, .cone_rate_rad_s = 2.0};
  auto s = testing::coning_samples(motion, 100.0, seconds);
  for (auto& x : s) x.accel_m_s2 = Eigen::Vector3d(0, 0, 9.81);
  return s;
}

TEST(MqttPublisher, ThreeDaemonsPublishEveryEstimateAndOutliveABrokerRestart) {
  Broker broker;
  Subscriber subscriber(broker.port(), "fleet/#");
  constexpr double kRateHz = 20.0;
  constexpr int kDaemons = 3;
  std::vector<std::unique_ptr<MqttPublisher>> publishers;
  std::vector<std::unique_ptr<testing::Rig>> rigs;
  for (int i = 0; i < kDaemons; ++i) {
    MqttConfig config;
    config.url = broker.url();
    config.topic_prefix = "fleet/imu" + std::to_string(i);
    config.rate_hz = kRateHz;
    publishers.push_back(std::make_unique<MqttPublisher>(config));
    EmulatorOptions e;
    e.protocol = "mip";
    e.loop = true;
    rigs.push_back(std::make_unique<testing::Rig>(
        e, turning(3.0), daemon::DaemonConfig{},
        [&](daemon::Daemon& d) { d.add_live_sink(*publishers.back()); }));
    rigs.back()->play();
  }
  const auto start = Clock::now();
  for (int i = 0; i < kDaemons; ++i) {
    const std::string prefix = "fleet/imu" + std::to_string(i);
    ASSERT_TRUE(
        subscriber.wait_for(prefix + "/status", start - std::chrono::seconds(5), 5,
                            [](const Subscriber::Message& m) { return m.text == "online"; }))
        << prefix;
  }

  // Up: every estimate on the 20 Hz grid reaches the subscriber, from every daemon.
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  const auto up_from = start + std::chrono::milliseconds(500), up_to = Clock::now();
  const auto before_restart = subscriber.messages();
  for (int i = 0; i < kDaemons; ++i) {
    const std::string prefix = "fleet/imu" + std::to_string(i);
    const auto got = attitudes(before_restart, prefix, up_from, up_to);
    expect_every_estimate(got, kRateHz, prefix);
    const double seconds = std::chrono::duration<double>(up_to - up_from).count();
    EXPECT_NEAR(static_cast<double>(got.size()) / seconds, kRateHz, 3.0) << prefix;
    EXPECT_TRUE(subscriber.wait_for(prefix + "/device", start, 1, [](const Subscriber::Message& m) {
      return m.body.is_object() && m.body["class"] == "DEVICE" && m.body["connected"] == true;
    })) << prefix;
    EXPECT_TRUE(subscriber.wait_for(prefix + "/health", start, 1, [](const Subscriber::Message& m) {
      return m.body.is_object() && m.body["published"].get<int>() > 0;
    })) << prefix;
  }

  // Down: the daemons go on serving their TCP clients at the full sample rate.
  broker.stop();
  daemon::ProtocolClient client(rigs[0]->address());
  client.send("?WATCH={\"enable\":true};\n");
  int lines_while_down = 0;
  const auto down_until = Clock::now() + std::chrono::milliseconds(1500);
  while (Clock::now() < down_until) {
    const std::string line = client.line(0.1);
    if (line.find("\"class\":\"ATT\"") != std::string::npos) ++lines_while_down;
  }
  EXPECT_GE(lines_while_down, 100) << "the daemon's clients were held up by the lost broker";
  EXPECT_FALSE(publishers[0]->connected());

  // Back: each daemon connects again, says it is online, and publishes at its rate again.
  broker.start();
  const auto restarted = Clock::now();
  for (int i = 0; i < kDaemons; ++i) {
    const std::string prefix = "fleet/imu" + std::to_string(i);
    EXPECT_TRUE(
        subscriber.wait_for(prefix + "/status", restarted, 15,
                            [](const Subscriber::Message& m) { return m.text == "online"; }))
        << prefix;
  }
  const auto resumed = Clock::now();
  std::this_thread::sleep_for(std::chrono::milliseconds(2000));
  const auto after = subscriber.messages();
  for (int i = 0; i < kDaemons; ++i) {
    const std::string prefix = "fleet/imu" + std::to_string(i);
    // From a little after it said online: the queued backlog has gone out by then.
    const auto got =
        attitudes(after, prefix, resumed + std::chrono::milliseconds(300), Clock::now());
    expect_every_estimate(got, kRateHz, prefix + " after the restart");
    EXPECT_GE(publishers[i]->counters().connects, 2u) << prefix;
  }

  // A daemon that stops says so, retained.
  const auto stopping = Clock::now();
  rigs[1].reset();
  publishers[1].reset();
  EXPECT_TRUE(
      subscriber.wait_for("fleet/imu1/status", stopping, 3,
                          [](const Subscriber::Message& m) { return m.text == "offline"; }));
  rigs.clear();
}

TEST(MqttPublisher, ADaemonThatVanishesIsDeclaredOfflineByItsLastWill) {
  Broker broker;
  Subscriber subscriber(broker.port(), "will/#");
  // The real executable, on a device that is not there (it keeps retrying), killed outright.
  const pid_t daemon = ::fork();
  if (daemon == 0) {
    const std::string url = broker.url();
    ::execl(IMUTRACK_BINARY, "imutrack", "run", "--device", "/nonexistent/imu", "--protocol", "mip",
            "--listen", "127.0.0.1:0", "--mqtt", url.c_str(), "--topic", "will/test",
            "--mqtt-keepalive", "5", "--log-level", "off", nullptr);
    ::_exit(127);
  }
  const auto start = Clock::now();
  const bool online =
      subscriber.wait_for("will/test/status", start, 10,
                          [](const Subscriber::Message& m) { return m.text == "online"; });
  ::kill(daemon, SIGKILL);
  ::waitpid(daemon, nullptr, 0);
  ASSERT_TRUE(online);
  const auto killed = Clock::now();
  // Its connection dropped without a DISCONNECT: the broker publishes its will at once (one whose
  // network went silent would wait 1.5 keep-alives, 7.5 s here), retained, so a subscriber that
  // comes later is told too: asked afresh each second, not only the live message.
  bool offline = false;
  while (!offline && Clock::now() - killed < std::chrono::seconds(12)) {
    offline = subscriber.wait_for("will/test/status", killed, 0.5,
                                  [](const Subscriber::Message& m) { return m.text == "offline"; });
    Subscriber late(broker.port(), "will/test/status");
    offline =
        offline || late.wait_for("will/test/status", killed, 0.5,
                                 [](const Subscriber::Message& m) { return m.text == "offline"; });
  }
  EXPECT_TRUE(offline);
}

// A broker that misbehaves on a loopback port: it answers each of the first connections' CONNECT
// with the bytes given (one answer per connection), then closes.
class MisbehavingBroker {
 public:
  MisbehavingBroker(int port, std::vector<std::string> answers) {
    listener_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    const int one = 1;
    ::setsockopt(listener_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::bind(listener_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
        ::listen(listener_, 4) != 0) {
      throw std::runtime_error("cannot listen on the broker's port");
    }
    thread_ = std::thread([this, answers = std::move(answers)] {
      for (const std::string& answer : answers) {
        const int c = ::accept(listener_, nullptr, nullptr);
        if (c < 0) return;
        char connect[512];
        [[maybe_unused]] const ssize_t got = ::recv(c, connect, sizeof connect, 0);
        [[maybe_unused]] const ssize_t sent = ::send(c, answer.data(), answer.size(), MSG_NOSIGNAL);
        ++answered;
        char rest[512];
        while (::recv(c, rest, sizeof rest, 0) > 0) {
        }  // until the client gives up on this connection
        ::close(c);
      }
    });
  }
  ~MisbehavingBroker() {
    ::shutdown(listener_, SHUT_RDWR);
    thread_.join();
    ::close(listener_);
  }
  std::atomic<int> answered{0};

 private:
  int listener_ = -1;
  std::thread thread_;
};

// A malformed packet, and a broker refusing the CONNECT: each is logged, and the publisher comes
// back with its back-off to a real broker on the same port (libmosquitto's own thread stopped for
// good after the first).
TEST(MqttPublisher, AMalformedPacketOrARefusalIsLoggedAndTheConnectionComesBack) {
  auto log = std::make_shared<spdlog::sinks::ringbuffer_sink_mt>(64);
  spdlog::default_logger()->sinks().push_back(log);
  const spdlog::level::level_enum level_before = spdlog::get_level();
  spdlog::set_level(spdlog::level::info);
  Broker broker;
  broker.stop();
  MqttConfig config;
  config.url = broker.url();
  config.topic_prefix = "wild/test";
  std::unique_ptr<MqttPublisher> publisher;
  {
    // A packet of the reserved type 15, then a CONNACK of 5: not authorised.
    MisbehavingBroker wild(broker.port(),
                           {std::string("\xf0\x00", 2), std::string("\x20\x02\x00\x05", 4)});
    publisher = std::make_unique<MqttPublisher>(config);
    const auto until = Clock::now() + std::chrono::seconds(10);
    while (wild.answered.load() < 2 && Clock::now() < until) {
      std::this_thread::yield();
    }
    EXPECT_EQ(wild.answered.load(), 2);
  }
  broker.start();
  Subscriber subscriber(broker.port(), "wild/#");
  const bool online =
      subscriber.wait_for("wild/test/status", Clock::now() - std::chrono::hours(1), 15,
                          [](const Subscriber::Message& m) { return m.text == "online"; });
  EXPECT_TRUE(online);
  EXPECT_TRUE(publisher->connected());
  publisher.reset();
  spdlog::default_logger()->sinks().pop_back();
  spdlog::set_level(level_before);
  std::string said;
  for (const std::string& line : log->last_formatted()) said += line;
  EXPECT_NE(said.find("connection lost: "), std::string::npos) << said;
  EXPECT_NE(said.find("the broker refused the connection: "), std::string::npos) << said;
  EXPECT_NE(said.find("connected again"), std::string::npos) << said;
}

TEST(MqttPublisher, WithNoBrokerTheQueueKeepsTheNewestAndStoppingDoesNotWait) {
  MqttConfig config;
  config.url = "mqtt://127.0.0.1:" + std::to_string(free_loopback_port());  // nobody there
  config.rate_hz = 0;                                                       // every estimate
  config.queue_lines = 8;
  const auto begin = Clock::now();
  {
    MqttPublisher publisher(config);
    Estimate e;
    for (int i = 0; i < 100; ++i) {
      e.t_s = i * 0.01;
      publisher.on_estimate(e, "{\"class\":\"ATT\"}\n");
    }
    EXPECT_FALSE(publisher.connected());
    EXPECT_EQ(publisher.counters().published, 0u);
    EXPECT_EQ(publisher.counters().dropped, 92u);
  }
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - begin).count(), 3.0);
}

TEST(MqttPublisher, BadUrlsAndTopicsAreRefusedWithTheirReason) {
  auto message_of = [](const std::string& url, const std::string& prefix) -> std::string {
    MqttConfig c;
    c.url = url;
    c.topic_prefix = prefix;
    try {
      MqttPublisher p(c);
    } catch (const std::exception& e) {
      return e.what();
    }
    return "(no error)";
  };
  EXPECT_EQ(message_of("mqtts://broker", "a"),
            "url: mqtts://broker: mqtts:// (TLS) is not supported; use mqtt://HOST[:PORT]");
  EXPECT_EQ(message_of("http://broker", "a"),
            "url: http://broker: unknown scheme \"http\" (expected mqtt://HOST[:PORT])");
  EXPECT_EQ(message_of("mqtt://broker:99999", "a"),
            "url: mqtt://broker:99999: port \"99999\" is not a number from 1 to 65535");
  EXPECT_EQ(message_of("mqtt://:1883", "a"),
            "url: mqtt://:1883: no host (expected mqtt://HOST[:PORT])");
  // From the command line: refused before the daemon listens, exit 1.
  const auto run = testing::run_imutrack(
      "run --device /nonexistent --protocol mip --listen 127.0.0.1:0 --mqtt mqtts://broker");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_EQ(run.err,
            "imutrack run: error: --mqtt: mqtts://broker: mqtts:// (TLS) is not supported; use "
            "mqtt://HOST[:PORT]\n");
  EXPECT_EQ(message_of("mqtt://127.0.0.1:1", "fleet/\xff\xfe"),
            "topic_prefix: not valid UTF-8 of at most 65,519 bytes (MQTT topics are UTF-8 text)");
  EXPECT_EQ(message_of("mqtt://127.0.0.1:1", std::string("fleet/a\0b", 9)),
            "topic_prefix: not valid UTF-8 of at most 65,519 bytes (MQTT topics are UTF-8 text)");
  EXPECT_EQ(message_of("mqtt://127.0.0.1:1", "fleet/#"),
            "topic_prefix: \"fleet/#\" is not a topic prefix (expected a/b/c: no wildcards + or #, "
            "no trailing /)");
}

TEST(BrokerUrl, AcceptsHostsPortsAndBracketedIpv6) {
  EXPECT_EQ(parse_broker_url("mqtt://example.org").host, "example.org");
  EXPECT_EQ(parse_broker_url("mqtt://example.org").port, 1883);
  EXPECT_EQ(parse_broker_url("10.0.0.2:1884").port, 1884);
  EXPECT_EQ(parse_broker_url("mqtt://[::1]:1885/").host, "::1");
  EXPECT_EQ(parse_broker_url("mqtt://[::1]:1885/").port, 1885);
  EXPECT_THROW(parse_broker_url("mqtt://[::1"), std::invalid_argument);
  EXPECT_THROW(parse_broker_url("mqtt://host:"), std::invalid_argument);
}

TEST(LineQueue, DropsTheOldestWhenFullAndKeepsOrder) {
  LineQueue q(3, 64);
  for (int i = 1; i <= 5; ++i) q.push("line " + std::to_string(i) + "\n");
  EXPECT_EQ(q.dropped(), 2u);
  std::string out;
  std::vector<std::string> got;
  while (q.pop(out)) got.push_back(out);
  EXPECT_EQ(got, (std::vector<std::string>{"line 3", "line 4", "line 5"}));
  EXPECT_FALSE(q.pop(out));
}

}  // namespace
}  // namespace imutrack::mqtt
