// The daemon end to end on pseudo-terminals with the emulated IMU, no mocks of the loop.
#include "imutrack/daemon/daemon.hpp"
#include "imutrack/daemon/device_message.hpp"

#include <gtest/gtest.h>
#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <thread>

#include "imutrack/daemon/protocol_client.hpp"
#include "imutrack/drivers/protocols/encoder.hpp"
#include "imutrack/drivers/serial/emulated_imu.hpp"
#include "imutrack/logs/sample_log_reader.hpp"
#include "imutrack/logs/sample_log_writer.hpp"
#include "imutrack/tracker/s3.hpp"
#include "imutrack/tracker/tracker.hpp"
#include "support/clockless_stream.hpp"
#include "support/daemon_rig.hpp"
#include "support/decoder_harness.hpp"
#include "support/run_command.hpp"
#include "support/synthetic_motion.hpp"
#include "support/temp_dir.hpp"

namespace imutrack {
namespace {

using daemon::ProtocolClient;
using nlohmann::json;
using testing::Rig;

std::vector<ImuSample> coning(double rate_hz, double seconds) {
  const testing::ConingMotion motion{.half_cone_rad = 0.3, .cone_rate_rad_s = 2.0};
  auto s = testing::coning_samples(motion, rate_hz, seconds);
  for (auto& x : s) x.accel_m_s2 = Eigen::Vector3d(0, 0, 9.81);
  return s;
}

// Reads lines until one of class `klass` (skipping others, e.g. ATT), or timeout.
json wait_for(ProtocolClient& c, const std::string& klass, double timeout_s = 3.0) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    const std::string line = c.line(0.2);
    if (line.empty()) continue;
    json j = json::parse(line);
    if (j["class"] == klass) return j;
  }
  return json();
}

// Waits until the daemon has tracked at least n samples, by its ?DEVICE count: a scenario paced
// by what the daemon did, not by a guess at how long that takes. The count reached (below n
// after timeout_s).
std::uint64_t wait_for_samples(ProtocolClient& c, std::uint64_t n, double timeout_s = 10.0) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  std::uint64_t samples = 0;
  while (samples < n && std::chrono::steady_clock::now() < deadline) {
    c.send("?DEVICE;\n");
    if (const auto d = daemon::read_device_message(wait_for(c, "DEVICE"))) samples = d->samples;
  }
  return samples;
}

Eigen::Quaterniond q_of(const json& j) {
  return {j["q"][0].get<double>(), j["q"][1].get<double>(), j["q"][2].get<double>(),
          j["q"][3].get<double>()};
}

// The first 400 samples of the bundled x-io recording (real timestamp jitter), from t = 0.
std::vector<ImuSample> xio_start() {
  SampleLogReader reader(std::string(IMUTRACK_SOURCE_DIR) +
                         "/recordings/xio_fusion/sensor_data.csv.gz");
  std::vector<ImuSample> out;
  for (ImuSample s; out.size() < 400 && reader.next(s);) out.push_back(s);
  return out;
}

// The samples as a decoder gives them back after encoding them in `protocol`.
testing::CollectingSink through_the_wire(const std::vector<ImuSample>& samples,
                                         const std::string& protocol) {
  auto encoder = make_encoder(protocol);
  auto decoder = make_decoder(protocol);
  testing::CollectingSink sink;
  for (const auto& s : samples) {
    std::vector<std::uint8_t> bytes;
    encoder->encode(s, bytes);
    decoder->feed(bytes, 0.0, sink);
  }
  return sink;
}

TEST(Daemon, StreamedOrientationEqualsAnOfflineReplayOfTheSameRecording) {
  const auto samples = xio_start();
  EmulatorOptions e;
  e.protocol = "mip";
  e.speed = 10.0;
  Rig rig(e, samples);
  ProtocolClient client(rig.address());
  EXPECT_EQ(json::parse(client.line())["class"], "VERSION");
  client.send("?WATCH={\"enable\":true};\n");
  EXPECT_EQ(wait_for(client, "WATCH")["enable"], true);
  rig.play();
  std::vector<json> att;
  while (att.size() < samples.size()) {
    const std::string line = client.line(2.0);
    if (line.empty()) break;
    att.push_back(json::parse(line));
  }
  ASSERT_EQ(att.size(), samples.size());

  // Offline: the same samples through the same encoding (float32) and the tracker.
  const testing::CollectingSink sink = through_the_wire(samples, "mip");
  Tracker offline;
  for (std::size_t k = 0; k < sink.samples.size(); ++k) {
    const Estimate& o = offline.update(sink.samples[k].imu);
    const json& a = att[k];
    ASSERT_EQ(a["class"], "ATT");
    EXPECT_EQ(a["seq"].get<std::uint64_t>(), k);
    EXPECT_NEAR(a["time"].get<double>(), o.t_s, 1e-6);
    ASSERT_LT(s3::rotation_angle(q_of(a).normalized(), o.q), 1e-8) << "sample " << k;
    // The correction's internal state, as printed (7 and 4 decimals).
    EXPECT_NEAR(a["bias_sigma"].get<double>(), o.bias_sigma_rad_s, 1e-7) << "sample " << k;
    EXPECT_NEAR(a["inclination_error"].get<double>(), o.inclination_error_deg, 1e-4);
    EXPECT_NEAR(a["heading_error"].get<double>(), o.heading_error_deg, 1e-4);
    EXPECT_NEAR(a["scale_error"].get<double>(), o.gyro_scale_error, 1e-6);
  }
}

TEST(Daemon, SurvivesCorruptionAndAReplugWithCountersThatMatch) {
  const auto samples = coning(200.0, 3.0);
  EmulatorOptions e;
  e.protocol = "mip";
  e.speed = 3.0;  // 1 s of playing
  e.corrupt_rate = 0.001;
  e.disconnect_after_s = 0.4;
  e.reconnect_after_s = 0.3;
  Rig rig(e, samples);
  ProtocolClient client(rig.address());
  client.send("?WATCH={\"enable\":true};\n");
  ASSERT_FALSE(wait_for(client, "WATCH").is_null());  // watching before the first sample
  rig.play();
  int resumed = 0;
  std::size_t received = 0;
  for (;;) {
    const std::string line = client.line(1.5);
    if (line.empty()) break;
    const json j = json::parse(line);
    if (j["class"] != "ATT") continue;
    ++received;
    if (j["status"].get<unsigned>() & kStatusResumed) ++resumed;
  }
  client.send("?DEVICE;\n");
  const auto device = daemon::read_device_message(wait_for(client, "DEVICE"));
  ASSERT_TRUE(device);
  const auto& c = rig.imu->counters();
  EXPECT_EQ(c.disconnects, 1u);
  EXPECT_EQ(device->reconnects, 1u);
  EXPECT_TRUE(device->connected);
  EXPECT_EQ(device->protocol, "mip");
  EXPECT_EQ(resumed, 1);
  EXPECT_GT(device->checksum_errors, 0u);
  // Every corrupted byte costs at most its frame; the unplug costs at most what was in flight.
  EXPECT_GE(received + c.bytes_corrupted + 20, samples.size());
  EXPECT_EQ(device->samples, received);
  EXPECT_EQ(device->mode, "6d");  // auto, resolved by MIP's gyro and accel
}

// A device clock that restarts at 0 (a brown-out) or leaps a day ahead once: every sample is
// still integrated, the times go on increasing, the jump is flagged once and counted in ?DEVICE,
// and the orientation is the one of the clock that never jumped (in gyro mode: the drift
// correction's period would fall a sample earlier or later on the last bit of a time).
TEST(Daemon, ADeviceClockThatJumpsIsRebasedAndTheEstimateKeepsMoving) {
  const auto samples = coning(200.0, 3.0);
  daemon::DaemonConfig gyro_only;
  gyro_only.tracker.mode = TrackingMode::gyro;
  for (const double jump_s : {-2.0, 86400.0}) {
    EmulatorOptions e;
    e.protocol = "mip";
    e.speed = 3.0;
    e.clock_jump_at_s = 2.0;
    e.clock_jump_s = jump_s;
    Rig rig(e, samples, gyro_only);
    ProtocolClient client(rig.address());
    client.send("?WATCH={\"enable\":true};\n");
    ASSERT_FALSE(wait_for(client, "WATCH").is_null());
    rig.play();
    std::vector<json> att;
    while (att.size() < samples.size()) {
      const std::string line = client.line(2.0);
      if (line.empty()) break;
      const json j = json::parse(line);
      if (j["class"] == "ATT") att.push_back(j);
    }
    ASSERT_EQ(att.size(), samples.size()) << "jump " << jump_s;
    int rebased = 0;
    for (std::size_t k = 1; k < att.size(); ++k) {
      ASSERT_GT(att[k]["time"].get<double>(), att[k - 1]["time"].get<double>()) << k;
      if (att[k]["status"].get<unsigned>() & kStatusTimeRebased) ++rebased;
    }
    EXPECT_EQ(rebased, 1) << "jump " << jump_s;
    Tracker unjumped(gyro_only.tracker);
    for (const auto& s : through_the_wire(samples, "mip").samples) unjumped.update(s.imu);
    EXPECT_LT(s3::rotation_angle(q_of(att.back()).normalized(), unjumped.estimate().q), 1e-6)
        << "jump " << jump_s;
    client.send("?DEVICE;\n");
    const json device = wait_for(client, "DEVICE");
    EXPECT_EQ(device["timing"]["discontinuities"], 1) << device.dump();
    EXPECT_NEAR(device["timing"]["last_discontinuity_s"].get<double>(), jump_s + 0.005, 1e-3);
    EXPECT_EQ(device["samples"].get<std::size_t>(), samples.size());
  }
}

// Two watching clients: one that never reads (a 4 KiB receive buffer), and one that does.
struct StalledAndReader {
  ProtocolClient stalled, reader;
  explicit StalledAndReader(const std::string& address) : stalled(address, 4096), reader(address) {
    stalled.send("?WATCH={\"enable\":true};\n");
    reader.send("?WATCH={\"enable\":true};\n");
  }
};

TEST(Daemon, AClientThatNeverReadsDoesNotDelayAnother) {
  const auto samples = coning(1000.0, 20.0);  // 20,001 samples, some 4.6 MB of ATT lines
  EmulatorOptions e;
  e.protocol = "mip";
  e.speed = 20.0;
  Rig rig(e, samples);
  StalledAndReader clients(rig.address());
  ProtocolClient& reader = clients.reader;
  ASSERT_FALSE(wait_for(reader, "WATCH").is_null());
  rig.play();
  std::size_t received = 0;
  for (;;) {
    const std::string line = reader.line(1.5);
    if (line.empty()) break;
    received += line.find("\"ATT\"") != std::string::npos;
  }
  EXPECT_EQ(received, samples.size());
  reader.send("?DEVICE;\n");
  const json device = wait_for(reader, "DEVICE");
  EXPECT_GT(device["dropped_lines"].get<std::uint64_t>(),
            0u);  // the stalled client's, oldest first
  EXPECT_EQ(device["clients"], 2);
}

TEST(Daemon, AClientThatReadsNothingForTheStallLimitIsClosed) {
  const auto samples = coning(1000.0, 30.0);
  EmulatorOptions e;
  e.protocol = "mip";
  e.speed = 10.0;
  daemon::DaemonConfig config;
  config.client_stall_s = 0.5;
  Rig rig(e, samples, config);
  StalledAndReader clients(rig.address());
  ProtocolClient& reader = clients.reader;
  ASSERT_FALSE(wait_for(reader, "WATCH").is_null());
  rig.play();
  daemon::DeviceMessage device;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (std::chrono::steady_clock::now() < deadline) {
    reader.send("?DEVICE;\n");
    device = daemon::read_device_message(wait_for(reader, "DEVICE")).value_or(device);
    if (device.stalled_clients == 1) break;
  }
  EXPECT_EQ(device.stalled_clients, 1u);
  EXPECT_EQ(device.clients, 1u);  // the reader, which kept up, is still served
  EXPECT_FALSE(wait_for(reader, "ATT").is_null());
}

TEST(Daemon, MalformedRequestsAndFloodsAreAnsweredAndContained) {
  EmulatorOptions e;
  e.protocol = "mip";
  Rig rig(e, coning(100.0, 1.0));
  ProtocolClient client(rig.address(), 0);
  client.line();  // VERSION
  // Bytes that are not UTF-8 among them (a serialiser that throws on them would stop the daemon).
  client.send("hello\n?WATCH={\"enable\":\"yes\"};\n?WATCH={\"rate\":-1}\n?POLL=1;\n" +
              std::string(10000, 'x') + "\n?NOPE;\n?\xff\n?PO\xc3LL=\xfe;\n");
  for (int i = 0; i < 8; ++i) {
    const json j = json::parse(client.line());
    EXPECT_EQ(j["class"], "ERROR") << j.dump();
    EXPECT_FALSE(j["message"].get<std::string>().empty());
  }
  // A flood of requests: every one answered, in order, and the connection stays up.
  std::string flood;
  for (int i = 0; i < 2000; ++i) flood += "?POLL;\n";
  client.send(flood);
  int answers = 0;
  while (answers < 2000) {
    const std::string line = client.line(2.0);
    if (line.empty()) break;
    answers += json::parse(line)["class"] == "POLL";
  }
  EXPECT_EQ(answers, 2000);
  client.send("?DEVICE;\n");
  EXPECT_EQ(wait_for(client, "DEVICE")["protocol"], "mip");
}

TEST(Daemon, TareMakesTheCurrentOrientationTheReferenceAndUnixSocketsWork) {
  testing::TempDir sockets;
  EmulatorOptions e;
  e.protocol = "mip";
  e.speed = 5.0;
  daemon::DaemonConfig config;
  config.listen = "unix:" + sockets.file("imutrack.sock");
  Rig rig(e, coning(100.0, 2.0), config);
  ProtocolClient client(config.listen);
  EXPECT_EQ(json::parse(client.line())["class"], "VERSION");
  rig.play();
  ASSERT_GE(wait_for_samples(client, 30), 30u);
  client.send("?TARE;\n?POLL;\n");
  const json tare = wait_for(client, "TARE");
  ASSERT_FALSE(tare.is_null());
  const json poll = wait_for(client, "POLL");
  // Right after the tare, the orientation reported is (about) the identity.
  EXPECT_LT(s3::rotation_angle(q_of(poll).normalized()), 0.05);
  const json& r = tare["reference"];
  const Eigen::Quaterniond reference(r[0].get<double>(), r[1].get<double>(), r[2].get<double>(),
                                     r[3].get<double>());
  EXPECT_GT(s3::rotation_angle(reference.normalized()), 0.1);  // the coning pose it replaced
}

// 3 s at rest at 200 Hz, gyro bias (3, −2, 4) mrad/s with a little noise on x, played at 4×, and
// a daemon that estimates the bias over 0.5 s.
struct RestRig {
  EmulatorOptions emulator;
  daemon::DaemonConfig config;
  std::vector<ImuSample> rest = std::vector<ImuSample>(600);
  RestRig() {
    for (std::size_t k = 0; k < rest.size(); ++k) {
      rest[k].t_s = 0.005 * static_cast<double>(k);
      rest[k].gyro_rad_s = {0.003 + 1e-4 * std::sin(k), -0.002, 0.004};
      rest[k].accel_m_s2 = Eigen::Vector3d(0, 0, 9.81);
    }
    emulator.protocol = "mip";
    emulator.speed = 4.0;
    config.bias_rest_s = 0.5;
  }
};

TEST(Daemon, BiasReestimateAtRestIsAppliedAndRefusedInMotion) {
  RestRig r;
  const EmulatorOptions& e = r.emulator;
  const std::vector<ImuSample>& rest = r.rest;
  daemon::DaemonConfig& config = r.config;
  config.tracker.mode = TrackingMode::gyro;  // the bias as set, not as learned since
  Rig rig(e, rest, config);
  ProtocolClient client(rig.address());
  client.send("?BIAS;\n");
  rig.play();
  const json bias = wait_for(client, "BIAS", 3.0);
  ASSERT_FALSE(bias.is_null());
  EXPECT_EQ(bias["applied"], true);
  EXPECT_NEAR(bias["bias"][0].get<double>(), 0.003, 1e-4);
  EXPECT_NEAR(bias["bias"][2].get<double>(), 0.004, 1e-6);
  // An estimate made with it: one sample more than the daemon had when it answered.
  const std::uint64_t at_answer = wait_for_samples(client, 1);
  ASSERT_GT(wait_for_samples(client, at_answer + 1), at_answer);
  client.send("?POLL;\n");
  const json after = wait_for(client, "POLL");
  EXPECT_NEAR(after["bias"][1].get<double>(), -0.002, 1e-6);

  EmulatorOptions moving = e;
  Rig spinning(moving, coning(200.0, 3.0), config);
  ProtocolClient c2(spinning.address());
  c2.send("?BIAS;\n");
  spinning.play();
  const json refused = wait_for(c2, "BIAS", 3.0);
  EXPECT_EQ(refused["applied"], false);
  EXPECT_NE(refused["message"].get<std::string>().find("not at rest"), std::string::npos);
}

// A ?BIAS waiter is its connection: one that leaves is not answered, and the client that gets
// its descriptor next (the kernel hands out the lowest free one) is answered only for itself,
// once however often it asked.
TEST(Daemon, ABiasWaiterThatLeftIsNotAnsweredOnItsReusedDescriptor) {
  const RestRig r;
  Rig rig(r.emulator, r.rest, r.config);
  auto leaver = std::make_unique<ProtocolClient>(rig.address());
  leaver->send("?BIAS;\n?POLL;\n");
  ASSERT_FALSE(wait_for(*leaver, "POLL").is_null());  // the ?BIAS before it was handled
  leaver.reset();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the daemon sees it go

  ProtocolClient successor(rig.address());
  successor.send("?BIAS;\n?BIAS;\n");
  ProtocolClient bystander(rig.address());
  bystander.send("?POLL;\n");
  ASSERT_FALSE(wait_for(bystander, "POLL").is_null());
  rig.play();
  const json answer = wait_for(successor, "BIAS", 3.0);
  ASSERT_FALSE(answer.is_null());
  EXPECT_EQ(answer["applied"], true);
  EXPECT_FALSE(successor.wait_for("BIAS", 0.5)) << "answered more than once";
  EXPECT_FALSE(bystander.wait_for("BIAS", 0.1)) << "answered a client that did not ask";
}

// Every kind of reply, before the first sample and after, with a value JSON cannot hold in the
// request, parses back with a strict JSON parser.
TEST(Daemon, EveryReplyKindIsValidJsonBeforeAndAfterTheFirstSample) {
  EmulatorOptions e;
  e.protocol = "mip";
  e.speed = 4.0;
  daemon::DaemonConfig config;
  config.bias_rest_s = 0.2;
  Rig rig(e, coning(200.0, 2.0), config);
  ProtocolClient client(rig.address());
  const std::string requests =
      "?POLL;\n?DEVICE;\n?TARE;\n?WATCH={\"enable\":false,\"rate\":1e999};\n"
      "?WATCH={\"enable\":false,\"rate\":2.5};\n?NOPE\xff\xfe;\n";
  const auto expect_valid_replies = [&](const std::vector<std::string>& classes) {
    client.send(requests);
    for (const std::string& expected : classes) {
      const std::string line = client.line(3.0);
      ASSERT_FALSE(line.empty()) << "no reply of class " << expected;
      const json j = json::parse(line);  // throws on anything that is not JSON
      EXPECT_EQ(j["class"], expected) << line;
    }
  };
  ASSERT_EQ(json::parse(client.line())["class"], "VERSION");
  expect_valid_replies({"POLL", "DEVICE", "TARE", "ERROR", "WATCH", "ERROR"});
  rig.play();
  client.send("?BIAS;\n");
  ASSERT_FALSE(wait_for(client, "BIAS", 3.0).is_null());
  expect_valid_replies({"POLL", "DEVICE", "TARE", "ERROR", "WATCH", "ERROR"});
}

// A bad --listen is a usage error naming the value and what is wrong, before anything opens.
TEST(DaemonCli, BadListenAddressesAreRefusedWithTheirReason) {
  const std::pair<const char*, const char*> refused[] = {
      {":abc", "no host"},
      {"127.0.0.1:abc", "port \"abc\" is not a number from 0 to 65535"},
      {"127.0.0.1:70000", "port \"70000\" is not a number from 0 to 65535"},
      {"localhost", "no port"},
      {"::1:2948", "an IPv6 address goes in brackets"},
  };
  for (const auto& [address, reason] : refused) {
    const auto r = testing::run_imutrack(
        std::string("run --device /dev/imutrack-absent --protocol mip --listen '") + address + "'");
    EXPECT_EQ(r.exit_code, 2) << address;
    EXPECT_NE(r.err.find("--listen"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(reason), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

TEST(DaemonCli, SigtermDuringRecordingLeavesACompleteReadableLog) {
  testing::TempDir dir;
  const auto log = dir.file("play.csv");
  {
    SampleLogWriter w(log, {.accel = true});
    for (const auto& s : coning(200.0, 20.0)) w.write(s);
    w.close();
  }
  const auto link = dir.file("imu"), record = dir.file("recorded.csv"),
             capture = dir.file("recorded.imucap"), config = dir.file("imutrack.toml");
  // The keys of the config file are the flags' names; a flag would win over them.
  const std::string toml = "device = \"" + link +
                           "\"\nprotocol = \"mip\"\nlisten = \"127.0.0.1:0\"\n"
                           "record = \"" +
                           record + "\"\ncapture = \"" + capture + "\"\n";
  dir.write("imutrack.toml", toml);
  const std::string bin = IMUTRACK_BINARY;
  const std::string script =
      bin + " emulate --protocol mip --from " + log + " --link " + link +
      " >/dev/null 2>&1 & E=$!; " + testing::shell_wait_for_file(link) + bin + " run --config " +
      config + " 2>" + dir.file("run.err") + " & D=$!; " +
      // Stopped while it records: once a flush has written more than 150 rows.
      testing::shell_wait_until("[ \"$(wc -l <" + record + " 2>/dev/null)\" -gt 150 ] 2>/dev/null",
                                20) +
      "kill -TERM $D; wait $D; S=$?; kill $E; wait $E; exit $S";
  ASSERT_EQ(testing::run_command(script).exit_code, 0) << testing::read_file(dir.file("run.err"));
  // Every row whole and readable, in order.
  SampleLogReader reader(record);
  ImuSample s;
  std::size_t rows = 0;
  while (reader.next(s)) ++rows;
  EXPECT_GT(rows, 100u);
  const std::string text = testing::read_file(record);
  EXPECT_EQ(text.back(), '\n');
  EXPECT_NE(text.find("# protocol: mip"), std::string::npos);
  const auto decoded = testing::run_imutrack("decode --protocol mip " + capture);
  EXPECT_EQ(decoded.exit_code, 0) << decoded.err;
  EXPECT_NE(testing::read_file(dir.file("run.err")).find("stopped:"), std::string::npos);
}

}  // namespace
}  // namespace imutrack

namespace imutrack {
namespace {

TEST(DaemonCli, ConfigFilesAreCheckedAndTheExampleParses) {
  testing::TempDir dir;
  const auto bad = dir.write("bad.toml", "device = \"/dev/x\"\nprotocl = \"mip\"\n");
  auto r = testing::run_imutrack("run --config " + bad);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown key \"protocl\""), std::string::npos) << r.err;
  r = testing::run_imutrack("run --device /dev/x --protocol sbus");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--protocol: unknown protocol \"sbus\""), std::string::npos) << r.err;
  const auto bad_mode = dir.write("mode.toml", "device = \"/dev/x\"\nmode = \"7d\"\n");
  r = testing::run_imutrack("run --protocol mip --config " + bad_mode);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--mode: expected gyro, 6d, 9d or auto"), std::string::npos) << r.err;
  const auto bad_tau = dir.write("tau.toml", "device = \"/dev/x\"\ntau_accel = \"fast\"\n");
  r = testing::run_imutrack("run --protocol mip --config " + bad_tau);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(bad_tau + ":2: tau_accel: expected a number, as --tau-accel takes"),
            std::string::npos)
      << r.err;
  const auto bad_drift = dir.write("drift.toml", "device = \"/dev/x\"\n[drift]\nrest_min = 2\n");
  r = testing::run_imutrack("run --protocol mip --config " + bad_drift);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(bad_drift + ":2: [drift] has no parameter \"rest_min\""), std::string::npos)
      << r.err;
  const auto bad_value =
      dir.write("value.toml", "device = \"/dev/x\"\n[drift]\nrest_min_s = \"x\"\n");
  r = testing::run_imutrack("run --protocol mip --config " + bad_value);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(bad_value + ":2: drift.rest_min_s: expected a number"), std::string::npos)
      << r.err;
  // Values of the wrong type or out of range are refused as their flags refuse them, with the
  // file, line and key; never taken as absent.
  const std::pair<const char*, const char*> refused[] = {
      {"baud = \"fast\"", ":3: baud: expected an integer, as --baud takes"},
      {"listen = 2948", ":3: listen: expected a string, as --listen takes"},
      {"max_gap = \"x\"", ":3: max_gap: expected a number, as --max-gap takes"},
      {"log_level = \"verbose\"", ":3: log_level: --log-level: verbose not in"},
      {"max_gap = -1",
       ":3: max_gap: --max-gap: expected a number above 0 s (inf: no limit), got \"-1\""},
      {"max_gap = nan",
       ":3: max_gap: --max-gap: expected a number above 0 s (inf: no limit), got \"nan\""},
      {"baud = -1", ":3: baud: --baud: expected a whole number above 0, got \"-1\""},
      {"baud = 0", ":3: baud: --baud: expected a whole number above 0, got \"0\""},
      {"bias = [0.1, 0.2]", ":3: bias: --bias: expected three numbers bx,by,bz in rad/s"},
      {"socket_mode = \"0999\"", ":3: socket_mode: --socket-mode: expected permission bits"},
      {"socket_mode = \"7777\"",
       ":3: socket_mode: --socket-mode: expected permission bits in "
       "octal from 0 to 0777 such as 0660, got \"7777\""},
      {"max_clients = 0", ":3: max_clients: --max-clients: expected a whole number above 0"},
  };
  for (const auto& [line, expected] : refused) {
    const auto file = dir.write("typed.toml", std::string("device = \"/dev/x\"\nprotocol = "
                                                          "\"mip\"\n") +
                                                  line + "\n");
    r = testing::run_imutrack("run --config " + file + " --listen 127.0.0.1:0");
    EXPECT_EQ(r.exit_code, 2) << line;
    EXPECT_NE(r.err.find(file + expected), std::string::npos) << line << ": " << r.err;
  }
  r = testing::run_imutrack("run --device /dev/x --protocol mip --baud 0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--baud: expected a whole number above 0, got \"0\""), std::string::npos)
      << r.err;
  r = testing::run_imutrack("run --device /dev/x --protocol mip --config " + dir.file("."));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(dir.file(".") + ": not a regular file"), std::string::npos) << r.err;
  const auto broken = dir.write("broken.toml", "device = \n");
  r = testing::run_imutrack("run --config " + broken);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(broken + ":1:"), std::string::npos) << r.err;
  // The shipped example is valid: it gets as far as opening its (absent) device.
  const std::string example =
      std::string(IMUTRACK_SOURCE_DIR) + "/apps/imutrack/imutrack.example.toml";
  const std::string err = dir.file("run.err");
  const std::string script =
      std::string(IMUTRACK_BINARY) + " run --config " + example +
      " --listen 127.0.0.1:0 --record '' --capture '' --state-file '' --device "
      "/dev/imutrack-absent 2>" +
      err + " & D=$!; " + testing::shell_wait_for_text(err, "retrying") + "kill -TERM $D; wait $D";
  EXPECT_EQ(testing::run_command(script).exit_code, 0);  // SIGTERM: a clean exit 0
  const std::string log = testing::read_file(err);
  EXPECT_NE(log.find("/dev/imutrack-absent: no such serial port"), std::string::npos) << log;
  EXPECT_NE(log.find("retrying"), std::string::npos) << log;
}

}  // namespace
}  // namespace imutrack

namespace imutrack {
namespace {

TEST(Daemon, ReopeningRecordingsAfterARotationStartsFreshCompleteFiles) {
  testing::TempDir dir;
  EmulatorOptions e;
  e.protocol = "mip";
  e.speed = 2.0;
  daemon::DaemonConfig config;
  config.record_path = dir.file("samples.csv");
  config.capture_path = dir.file("raw.imucap");
  Rig rig(e, coning(200.0, 4.0), config);  // 2 s of playing, 800 samples
  ProtocolClient client(rig.address());
  rig.play();
  ASSERT_GE(wait_for_samples(client, 200), 200u);
  // logrotate: move the files away, then SIGHUP (here: the call the handler makes).
  std::filesystem::rename(config.record_path, dir.file("samples.csv.1"));
  std::filesystem::rename(config.capture_path, dir.file("raw.imucap.1"));
  rig.daemon->reopen_recordings();
  ASSERT_GE(wait_for_samples(client, 600), 600u);
  rig.daemon->stop();
  for (const char* name : {"samples.csv.1", "samples.csv"}) {
    SampleLogReader reader(dir.file(name));
    ImuSample s;
    std::size_t rows = 0;
    while (reader.next(s)) ++rows;
    EXPECT_GT(rows, 50u) << name;
    EXPECT_EQ(reader.table().metadata().front().first, "device") << name;
  }
  for (const char* name : {"raw.imucap.1", "raw.imucap"}) {
    const auto r = testing::run_imutrack("decode --protocol mip " + dir.file(name) + " -o " +
                                         dir.file(std::string(name) + ".csv"));
    EXPECT_EQ(r.exit_code, 0) << name << ": " << r.err;
  }
}

// A restart, or a SIGHUP with the files still in place, must not lose a row: the daemon never
// opens an existing file, it records under the next free name, and ?DEVICE says which.
TEST(Daemon, ARestartOrAReopenWithoutRotationKeepsEveryRowRecorded) {
  testing::TempDir dir;
  const std::string before = "# recorded before the restart\nt_s,gx,gy,gz\n0,0,0,0\n";
  dir.write("samples.csv", before);
  EmulatorOptions e;
  e.protocol = "mip";
  daemon::DaemonConfig config;
  config.record_path = dir.file("samples.csv");
  Rig rig(e, coning(200.0, 3.0), config);
  rig.play();
  ProtocolClient c(rig.address());
  ASSERT_GE(wait_for_samples(c, 150), 150u);
  c.send("?DEVICE;\n");
  const json first = wait_for(c, "DEVICE");
  EXPECT_EQ(first["recording"]["record"], dir.file("samples.1.csv")) << first.dump();
  EXPECT_GT(first["recording"]["rows"].get<int>(), 50) << first.dump();
  rig.daemon->reopen_recordings();  // SIGHUP, nothing rotated
  ASSERT_GE(wait_for_samples(c, 350), 350u);
  c.send("?DEVICE;\n");
  const json second = wait_for(c, "DEVICE");
  EXPECT_EQ(second["recording"]["record"], dir.file("samples.2.csv")) << second.dump();
  rig.daemon->stop();
  rig.server.join();
  EXPECT_EQ(testing::read_file(dir.file("samples.csv")), before);
  // The two files together hold one unbroken stream: no sample is missing at the reopen.
  std::vector<double> times;
  for (const char* name : {"samples.1.csv", "samples.2.csv"}) {
    SampleLogReader reader(dir.file(name));
    std::size_t rows = 0;
    for (ImuSample s; reader.next(s); ++rows) times.push_back(s.t_s);
    EXPECT_GT(rows, 50u) << name;
  }
  for (std::size_t k = 1; k < times.size(); ++k) {
    ASSERT_NEAR(times[k] - times[k - 1], 1.0 / 200.0, 1e-4) << "sample " << k;
  }
}

// Sensors without a clock, delivered as a USB-serial adapter does (62-byte packets or a 16 ms
// latency timer, jitter, a crystal 80 ppm fast): every sample arrives, none shares a time, the
// times follow the true ones, and the orientation is the one the true times give. Each protocol
// without a clock at 100, 285 and 1,000 Hz, at the lowest standard baud rate that carries it
// (VectorNav's ~110-byte $VNIMU records at 1 kHz would need more than 921600 baud). 4 s each;
// IMUTRACK_CLOCKLESS_SECONDS sets another length (issue 14's 10-minute runs:
// IMUTRACK_CLOCKLESS_SECONDS=600, one --gtest_filter per case).
struct ClocklessCase {
  const char* protocol;
  double rate_hz;
  bool vectornav_ascii = false;  ///< $VNIMU lines instead of VectorNav's binary output
};

class ClocklessDevice : public ::testing::TestWithParam<ClocklessCase> {};

std::string clockless_case_name(const ::testing::TestParamInfo<ClocklessCase>& info) {
  return std::string(info.param.protocol) + (info.param.vectornav_ascii ? "_ascii_" : "_") +
         std::to_string(static_cast<int>(info.param.rate_hz)) + "hz";
}

TEST_P(ClocklessDevice, BehindABurstyAdapterLosesNoSampleAndKeepsItsTimes) {
  const ClocklessCase c = GetParam();
  const char* seconds_env = std::getenv("IMUTRACK_CLOCKLESS_SECONDS");
  const double seconds = seconds_env ? std::atof(seconds_env) : 4.0;
  ASSERT_GE(seconds, 2.0) << "IMUTRACK_CLOCKLESS_SECONDS";
  testing::TempDir dir;
  EmulatorOptions e;
  e.protocol = c.protocol;
  e.protocol_options.vectornav_ascii = c.vectornav_ascii;
  e.adapter_latency_s = 0.016;
  e.jitter_s = 0.0003;
  e.crystal_ppm = 80.0;
  e.baud = testing::lowest_standard_baud(c.protocol, c.vectornav_ascii, c.rate_hz,
                                         coning(c.rate_hz, 1.0));
  ASSERT_GT(e.baud, 0) << "no standard baud rate carries this case";
  e.keep_true_times = true;
  daemon::DaemonConfig config;
  config.record_path = dir.file("samples.csv");
  config.baud = static_cast<int>(e.baud);  // the line's rate: the bytes behind a sample time it
  auto samples = coning(c.rate_hz, seconds);
  Rig rig(e, samples, config);
  rig.device = std::thread([&] { rig.imu->run(rig.stop); });
  rig.device.join();  // every sample sent; then until the daemon has them all
  ProtocolClient client(rig.address());
  wait_for_samples(client, samples.size(), 5.0);
  client.send("?DEVICE;\n");
  const json device = wait_for(client, "DEVICE");
  rig.daemon->stop();
  rig.server.join();
  const std::string name = std::string(c.protocol) + (c.vectornav_ascii ? " ascii" : "") + " at " +
                           std::to_string(c.rate_hz) + " Hz";
  EXPECT_EQ(device["out_of_order"], 0) << name << ": " << device.dump();
  EXPECT_EQ(device["timing"]["missing_periods"], 0) << name << ": " << device.dump();
  EXPECT_EQ(device["timing"]["pauses"], 0) << name << ": " << device.dump();
  EXPECT_TRUE(device["timing"]["late_reads"].is_number_unsigned()) << device.dump();
  EXPECT_EQ(device["timing"]["by_bytes"], true) << device.dump();
  std::vector<ImuSample> recorded;
  SampleLogReader reader(config.record_path);
  for (ImuSample s; reader.next(s);) recorded.push_back(s);
  const std::vector<double>& truth = rig.imu->true_times_s();
  ASSERT_EQ(recorded.size(), truth.size()) << name;  // no sample lost
  // After the first second: the times less their typical delay (no receiver can see that: a
  // frame is complete only when its last byte is in, and the adapter holds it on), and the
  // orientation from them against the same samples at their true times (the gyro alone: the
  // coning's accelerometer here is not consistent with its motion).
  std::size_t first = 0;
  while (truth[first] - truth.front() < 1.0) ++first;
  std::vector<double> delays;
  for (std::size_t k = first; k < truth.size(); ++k) delays.push_back(recorded[k].t_s - truth[k]);
  std::nth_element(delays.begin(), delays.begin() + delays.size() / 2, delays.end());
  const double typical = delays[delays.size() / 2];
  double worst = 0, error2 = 0;                      // s, s²
  std::size_t excursions = 0, after_late_write = 0;  // errors over 1 ms; those 0.5 s after one
  for (std::size_t k = first; k < truth.size(); ++k) {
    const double error = recorded[k].t_s - truth[k] - typical;
    error2 += error * error;
    worst = std::max(worst, std::abs(error));
    if (std::abs(error) > 1e-3) {
      ++excursions;
      const auto& late = rig.imu->late_writes();
      after_late_write += std::any_of(late.begin(), late.end(), [&](const auto& w) {
        return w.late_s > 1e-3 && w.due_s <= truth[k] + 0.05 && w.due_s > truth[k] - 0.5;
      });
    }
    if (k > 0) {
      EXPECT_GT(recorded[k].t_s, recorded[k - 1].t_s) << name << ", sample " << k;
    }
  }
  // The bytes around each sample bound its time (the daemon knows the line's baud rate): 0.03-0.10
  // ms worst measured in 4 s runs, 0.08-0.33 ms in 10-minute ones all eight at once. An earlier
  // set of those had 2.5 and 4.0 ms excursions at 100 Hz, cause unknown (the excursion count
  // below now says whether the emulator was woken late), so a test beside others allows 2 ms;
  // issue 14's 1 ms is asserted on the same code without a scheduler in clockless_timing_test.
  const double rms_ms = std::sqrt(error2 / static_cast<double>(truth.size() - first)) * 1e3;
  EXPECT_LT(worst, 2e-3) << name;
  EXPECT_LT(rms_ms, 0.5) << name;
  TrackerParams gyro_only;
  gyro_only.mode = TrackingMode::gyro;
  Tracker estimated(gyro_only), ideal(gyro_only);
  double angle2 = 0;
  for (std::size_t k = first; k < truth.size(); ++k) {
    ImuSample at_true = recorded[k];
    at_true.t_s = truth[k];
    const double a =
        s3::rotation_angle(estimated.update(recorded[k]).q.conjugate() * ideal.update(at_true).q);
    angle2 += a * a;
  }
  // 0.000-0.002 deg measured in 4 s runs (by the arrivals alone the 100 Hz text lines' times
  // were 6 ms late for their first 1.6 s: 0.14-0.16 deg).
  const double rms_deg =
      std::sqrt(angle2 / static_cast<double>(truth.size() - first)) * 180 / std::numbers::pi;
  std::printf(
      "%s at %.0f baud, %.0f s: %zu samples, %zu recorded; time error after the first second "
      "%.3f ms RMS, %.3f ms worst (%zu over 1 ms, %zu of them within 0.5 s after the emulator "
      "wrote over 1 ms late); orientation %.3f deg RMS\n",
      name.c_str(), e.baud, seconds, truth.size(), recorded.size(), rms_ms, worst * 1e3, excursions,
      after_late_write, rms_deg);
  EXPECT_LT(rms_deg, 0.1) << name;
}

INSTANTIATE_TEST_SUITE_P(
    Daemon, ClocklessDevice,
    ::testing::Values(ClocklessCase{"witmotion", 100.0}, ClocklessCase{"witmotion", 285.0},
                      ClocklessCase{"witmotion", 1000.0}, ClocklessCase{"ascii", 100.0},
                      ClocklessCase{"ascii", 285.0}, ClocklessCase{"ascii", 1000.0},
                      ClocklessCase{"vectornav", 100.0, true},
                      ClocklessCase{"vectornav", 285.0, true}),
    clockless_case_name);

TEST(DaemonCli, AnUnwritableRecordingStopsTheStartWithItsReason) {
  testing::TempDir dir;
  const std::string record = dir.file("absent/samples.csv");
  const auto r = testing::run_imutrack(
      "run --device /dev/imutrack-absent --protocol mip --listen "
      "127.0.0.1:0 --record " +
      record);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find(record + ": cannot create: No such file or directory"), std::string::npos)
      << r.err;
}

TEST(DemoCli, ShowsALiveLineAndExitsZero) {
  const auto r = testing::run_imutrack("demo --seconds 1.5");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("emulated mip IMU on /dev/pts/"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" Hz  roll "), std::string::npos) << r.out;
}

}  // namespace
}  // namespace imutrack
