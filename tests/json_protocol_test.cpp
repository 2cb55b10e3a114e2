// The daemon's replies are JSON a strict parser accepts, whatever the numbers: sequence numbers
// past 2^53 stay integers, non-finite values become null, bytes from outside that are not UTF-8
// become U+FFFD. Each line is parsed back with nlohmann-json.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "imutrack/daemon/device_message.hpp"
#include "imutrack/daemon/estimate_message.hpp"
#include "imutrack/daemon/json_protocol.hpp"
#include "imutrack/daemon/listen_address.hpp"
#include "imutrack/daemon/protocol_client.hpp"
#include "imutrack/daemon/stream_server.hpp"
#include "imutrack/logs/io_error.hpp"

namespace imutrack {
namespace {

using nlohmann::json;
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// One line, newline-terminated, holding one JSON object.
json parse_line(const std::string& line) {
  EXPECT_FALSE(line.empty());
  EXPECT_EQ(line.find('\n'), line.size() - 1) << line;
  return json::parse(line.substr(0, line.size() - 1));  // throws on invalid JSON
}

std::string estimate_line(const Estimate& e) {
  char out[daemon::kMaxLineBytes];
  const std::size_t n = daemon::format_estimate(out, "ATT", e);
  EXPECT_LE(n, sizeof out);
  return std::string(out, n);
}

TEST(JsonProtocol, SequenceNumbersPastTwoToThe33AreWrittenAsIntegers) {
  for (const std::uint64_t seq :
       {(std::uint64_t{1} << 33) + 3, std::uint64_t{9'007'199'254'740'993},
        std::numeric_limits<std::uint64_t>::max()}) {
    Estimate e;
    e.sequence = seq;
    e.status = 0xffffffffu;
    const std::string line = estimate_line(e);
    EXPECT_NE(line.find("\"seq\":" + std::to_string(seq) + "}"), std::string::npos) << line;
    const json j = parse_line(line);
    ASSERT_TRUE(j["seq"].is_number_unsigned());
    EXPECT_EQ(j["seq"].get<std::uint64_t>(), seq);
    EXPECT_EQ(j["status"].get<std::uint64_t>(), 0xffffffffu);
  }
}

TEST(JsonProtocol, NonFiniteEstimateFieldsAreNullAndHugeOnesStayNumbers) {
  Estimate e;
  e.t_s = kNan;
  e.q = Eigen::Quaterniond(kNan, kInf, -kInf, kNan);
  e.omega_rad_s = {kInf, 0.5, kNan};
  e.bias_rad_s = {-kInf, kNan, 1e-3};
  e.bias_sigma_rad_s = kNan;
  e.inclination_error_deg = kInf;
  e.heading_error_deg = -kInf;
  e.gyro_scale_error = kNan;
  const json j = parse_line(estimate_line(e));
  EXPECT_TRUE(j["time"].is_null());
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(j["q"][i].is_null()) << i;
  // Euler angles of a NaN quaternion are NaN too: null, like the quaternion.
  EXPECT_TRUE(j["roll"].is_null()) << j["roll"];
  EXPECT_TRUE(j["pitch"].is_null()) << j["pitch"];
  EXPECT_TRUE(j["yaw"].is_null()) << j["yaw"];
  EXPECT_TRUE(j["omega"][0].is_null());
  EXPECT_DOUBLE_EQ(j["omega"][1].get<double>(), 0.5);
  EXPECT_TRUE(j["bias"][0].is_null());
  EXPECT_TRUE(j["bias_sigma"].is_null());
  EXPECT_TRUE(j["inclination_error"].is_null());
  EXPECT_TRUE(j["heading_error"].is_null());
  EXPECT_TRUE(j["scale_error"].is_null());

  Estimate huge;
  huge.t_s = 1e300;  // a corrupt device clock: a number still, and the line still fits
  huge.omega_rad_s = {-1e200, 1e16, 0};
  const json h = parse_line(estimate_line(huge));
  EXPECT_NEAR(h["time"].get<double>() / 1e300, 1.0, 1e-9);
  EXPECT_NEAR(h["omega"][0].get<double>() / -1e200, 1.0, 1e-9);
}

// ATT's q is scalar first, as everywhere in imutrack: [w, x, y, z], each component in its place.
TEST(JsonProtocol, TheEstimatesQuaternionIsWrittenScalarFirst) {
  Estimate e;
  e.q = Eigen::Quaterniond(0.1, 0.3, 0.5, 0.7).normalized();
  const json j = parse_line(estimate_line(e));
  ASSERT_EQ(j["q"].size(), 4u);
  EXPECT_NEAR(j["q"][0].get<double>(), e.q.w(), 1e-9);
  EXPECT_NEAR(j["q"][1].get<double>(), e.q.x(), 1e-9);
  EXPECT_NEAR(j["q"][2].get<double>(), e.q.y(), 1e-9);
  EXPECT_NEAR(j["q"][3].get<double>(), e.q.z(), 1e-9);
}

// What format_estimate writes, read_estimate_message reads back (to the digits written); what it
// wrote as null reads as NaN; another class, or no object, is not an estimate.
TEST(EstimateMessage, ReadsBackWhatTheDaemonWritesAndNullsAsNan) {
  Estimate e;
  e.t_s = 12.5;
  e.q = Eigen::Quaterniond(0.1, 0.3, 0.5, 0.7).normalized();
  e.omega_rad_s = {0.25, -0.5, 1.0};
  e.bias_rad_s = {0.001, -0.002, 0.003};
  e.bias_sigma_rad_s = 0.0005;
  e.inclination_error_deg = 1.5;
  e.heading_error_deg = -2.25;
  e.gyro_scale_error = 0.001;
  e.status = 256 | 1024;
  e.sequence = 77;
  const auto m = daemon::read_estimate_message(parse_line(estimate_line(e)));
  ASSERT_TRUE(m);
  EXPECT_DOUBLE_EQ(m->time_s, 12.5);
  EXPECT_LT(m->q.angularDistance(e.q), 1e-8);
  EXPECT_NEAR(m->q.w(), e.q.w(), 1e-9);  // scalar first, as written
  EXPECT_LT((m->omega_rad_s - e.omega_rad_s).norm(), 1e-6);
  EXPECT_LT((m->bias_rad_s - e.bias_rad_s).norm(), 1e-7);
  EXPECT_NEAR(m->bias_sigma_rad_s, 0.0005, 1e-7);
  EXPECT_NEAR(m->inclination_error_deg, 1.5, 1e-4);
  EXPECT_NEAR(m->heading_error_deg, -2.25, 1e-4);
  EXPECT_NEAR(m->scale_error, 0.001, 1e-6);
  EXPECT_EQ(m->status, 256u | 1024u);
  EXPECT_EQ(m->seq, 77u);

  Estimate blank;
  blank.q = Eigen::Quaterniond(kNan, kNan, kNan, kNan);
  blank.bias_rad_s = {kNan, 0.5, kNan};
  const auto n = daemon::read_estimate_message(parse_line(estimate_line(blank)));
  ASSERT_TRUE(n);
  EXPECT_TRUE(std::isnan(n->q.w()) && std::isnan(n->roll_deg));
  EXPECT_TRUE(std::isnan(n->bias_rad_s.x()));
  EXPECT_DOUBLE_EQ(n->bias_rad_s.y(), 0.5);
  // An older daemon's line without scale_error, or a field of the wrong type: NaN, no throw.
  const auto old = daemon::read_estimate_message(
      json::parse(R"({"class":"ATT","time":"soon","q":[1,0,0,0],"status":null})"));
  ASSERT_TRUE(old);
  EXPECT_TRUE(std::isnan(old->time_s) && std::isnan(old->scale_error));
  EXPECT_EQ(old->status, 0u);
  EXPECT_FALSE(daemon::read_estimate_message(json::parse(R"({"class":"DEVICE"})")));
  EXPECT_FALSE(daemon::read_estimate_message(json::parse("[1,2]")));
  EXPECT_FALSE(daemon::read_estimate_message(json::parse(R"({"class":3})")));
}

// A DEVICE report as the daemon writes it (docs/protocol.md's example) reads into its fields;
// nulls and fields of another type read as 0, false, NaN or "", never as an exception.
TEST(DeviceMessage, ReadsTheReportsFieldsAndNullsAsNothing) {
  const auto d = daemon::read_device_message(json::parse(
      R"({"class":"DEVICE","path":"/tmp/imu3","protocol":"mip","connected":true,)"
      R"("backend":"/tmp/imu3 at 115200 baud","rate_hz":99.98,"samples":332,"reconnects":2,)"
      R"("out_of_order":1,"decoder":{"frames":331,"checksum_errors":3,"bytes_skipped":40,)"
      R"("unknown_messages":5,"truncated_frames":6},"tracker":{"mode":"9d"},"clients":7,)"
      R"("refused_clients":8,"stalled_clients":9,"dropped_lines":10,)"
      R"("recording":{"record":"/tmp/r.csv","capture":null,"rows":300},)"
      R"("timing":{"from":"device clock"},"error":"busy"})"));
  ASSERT_TRUE(d);
  EXPECT_EQ(d->path, "/tmp/imu3");
  EXPECT_EQ(d->protocol, "mip");
  EXPECT_TRUE(d->connected);
  EXPECT_EQ(d->backend, "/tmp/imu3 at 115200 baud");
  EXPECT_DOUBLE_EQ(d->rate_hz, 99.98);
  EXPECT_EQ(d->samples, 332u);
  EXPECT_EQ(d->reconnects, 2u);
  EXPECT_EQ(d->out_of_order, 1u);
  EXPECT_EQ(d->frames, 331u);
  EXPECT_EQ(d->checksum_errors, 3u);
  EXPECT_EQ(d->bytes_skipped, 40u);
  EXPECT_EQ(d->unknown_messages, 5u);
  EXPECT_EQ(d->truncated_frames, 6u);
  EXPECT_EQ(d->mode, "9d");
  EXPECT_EQ(d->clients, 7u);
  EXPECT_EQ(d->refused_clients, 8u);
  EXPECT_EQ(d->stalled_clients, 9u);
  EXPECT_EQ(d->dropped_lines, 10u);
  EXPECT_EQ(d->record, "/tmp/r.csv");
  EXPECT_EQ(d->capture, "");
  EXPECT_EQ(d->recorded_rows, 300u);
  EXPECT_EQ(d->timing_from, "device clock");
  EXPECT_EQ(d->error, "busy");

  const auto blank = daemon::read_device_message(
      json::parse(R"({"class":"DEVICE","path":null,"connected":"yes","rate_hz":null,)"
                  R"("samples":-4,"decoder":[1],"tracker":null,"recording":{"record":3}})"));
  ASSERT_TRUE(blank);
  EXPECT_EQ(blank->path, "");
  EXPECT_FALSE(blank->connected);
  EXPECT_TRUE(std::isnan(blank->rate_hz));
  EXPECT_EQ(blank->samples, 0u);
  EXPECT_EQ(blank->frames, 0u);
  EXPECT_EQ(blank->mode, "");
  EXPECT_EQ(blank->record, "");
  EXPECT_FALSE(daemon::read_device_message(json::parse(R"({"class":"ATT"})")));
  EXPECT_FALSE(daemon::read_device_message(json::parse("[1,2]")));
}

TEST(JsonProtocol, RepliesWriteNonFiniteNumbersAsNullAndBadBytesAsReplacements) {
  const daemon::Reply reply{{"class", "DEVICE"},
                            {"rate_hz", kNan},
                            {"timing", {{"period_s", kInf}}},
                            {"bias", daemon::Reply::array({-kInf, 1.5, kNan})},
                            {"samples", std::numeric_limits<std::uint64_t>::max()},
                            {"path", std::string("/dev/\xff\xfe", 7)}};
  const std::string line = daemon::to_line(reply);
  EXPECT_EQ(line.rfind("{\"class\":\"DEVICE\",", 0), 0u) << line;  // keys keep their order
  const json j = parse_line(line);
  EXPECT_TRUE(j["rate_hz"].is_null());
  EXPECT_TRUE(j["timing"]["period_s"].is_null());
  EXPECT_TRUE(j["bias"][0].is_null());
  EXPECT_DOUBLE_EQ(j["bias"][1].get<double>(), 1.5);
  EXPECT_EQ(j["samples"].get<std::uint64_t>(), std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(j["path"].get<std::string>(), "/dev/\xef\xbf\xbd\xef\xbf\xbd");

  const json error = parse_line(daemon::format_error(std::string("bad \xc3 request\n\"x\"", 18)));
  EXPECT_EQ(error["class"], "ERROR");
  const json version = parse_line(daemon::format_version());
  EXPECT_EQ(version["proto_major"], daemon::kProtocolMajor);
  EXPECT_EQ(version["proto_minor"], daemon::kProtocolMinor);
}

TEST(JsonProtocol, WatchRefusesARateThatIsNotAFiniteNumber) {
  std::string error;
  EXPECT_FALSE(daemon::parse_request("?WATCH={\"rate\":1e999};", error));
  EXPECT_NE(error.find("rate"), std::string::npos) << error;
  const auto ok = daemon::parse_request("?WATCH={\"enable\":true,\"rate\":10};", error);
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->watch_rate_hz, 10.0);
}

TEST(ListenAddress, BadPortsAndHostsAreRefusedWithTheirReason) {
  const auto reason = [](const char* text) {
    try {
      daemon::parse_listen_address(text);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(reason(":abc").find("no host"), std::string::npos) << reason(":abc");
  EXPECT_NE(reason("127.0.0.1:abc").find("port \"abc\" is not a number from 0 to 65535"),
            std::string::npos);
  EXPECT_NE(reason("127.0.0.1:70000").find("port \"70000\""), std::string::npos);
  EXPECT_NE(reason("127.0.0.1:").find("port \"\""), std::string::npos);
  EXPECT_NE(reason("127.0.0.1:-1").find("port \"-1\""), std::string::npos);
  EXPECT_NE(reason("127.0.0.1").find("no port"), std::string::npos);
  EXPECT_NE(reason("::1:2948").find("brackets"), std::string::npos);
  EXPECT_NE(reason("unix:").find("no socket path"), std::string::npos);

  const auto a = daemon::parse_listen_address("localhost:2948");
  EXPECT_EQ(a.host, "localhost");
  EXPECT_EQ(a.port, "2948");
  const auto v6 = daemon::parse_listen_address("[::1]:0");
  EXPECT_EQ(v6.host, "::1");
  const auto u = daemon::parse_listen_address("unix:/run/imutrack.sock");
  EXPECT_EQ(u.kind, daemon::ListenAddress::Kind::unix_socket);
  EXPECT_EQ(u.path, "/run/imutrack.sock");
}

TEST(ListenAddress, AHostNameIsResolvedAndTheBoundAddressIsNumeric) {
  daemon::StreamServer server("localhost:0", 4, 0660);
  const std::string& bound = server.bound_address();
  EXPECT_TRUE(bound.rfind("127.0.0.1:", 0) == 0 || bound.rfind("[::1]:", 0) == 0) << bound;
  EXPECT_GT(server.port(), 0);
  EXPECT_THROW(daemon::StreamServer("no-such-host.invalid:0", 4, 0660), IoError);
  EXPECT_THROW(daemon::StreamServer("127.0.0.1:99999", 4, 0660), IoError);
}

}  // namespace
}  // namespace imutrack
