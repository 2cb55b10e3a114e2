// The daemon's device while open: the port and its decoder on a pty, the bytes and samples since
// it opened, the sniffer that names what undecoded bytes look like, and the decoder counters kept
// across a close and a reopen.
#include "imutrack/daemon/device_connection.hpp"

#include <gtest/gtest.h>
#include <pty.h>
#include <unistd.h>

#include <vector>

#include "imutrack/drivers/protocols/encoder.hpp"
#include "imutrack/logs/io_error.hpp"
#include "support/decoder_harness.hpp"

namespace imutrack::daemon {
namespace {

// The pty's device side is the port; what the test writes to the other side arrives on it.
class Pty {
 public:
  Pty() { ::openpty(&writer_, &port_side_, name_, nullptr, nullptr); }
  ~Pty() {
    ::close(writer_);
    ::close(port_side_);
  }
  std::string path() const { return name_; }

 private:
  int writer_ = -1, port_side_ = -1;
  char name_[256] = {};
};

std::vector<std::uint8_t> mip_frames(int n) {
  const auto encoder = make_encoder("mip");
  std::vector<std::uint8_t> bytes;
  for (int k = 0; k < n; ++k) {
    ImuSample s;
    s.t_s = k * 0.01;
    s.gyro_rad_s = {0.1, 0, 0};
    s.accel_m_s2 = Eigen::Vector3d(0, 0, 9.81);
    encoder->encode(s, bytes);
  }
  return bytes;
}

TEST(DeviceConnection, APortThatIsNotThereThrowsAndStaysClosed) {
  DaemonConfig config;
  config.device = "/dev/imutrack-absent";
  config.protocol = "mip";
  DeviceConnection d(config);
  EXPECT_THROW(d.open(), IoError);
  EXPECT_FALSE(d.is_open());
  EXPECT_EQ(d.poll_fd(), -1);
  EXPECT_EQ(d.counters().frames, 0u);
}

TEST(DeviceConnection, CountsWhatArrivesAndKeepsTheDecodersCountersAcrossAReopen) {
  Pty pty;
  DaemonConfig config;
  config.device = pty.path();
  config.protocol = "mip";
  config.reconnect_max_s = 4;
  DeviceConnection d(config);
  d.open();
  ASSERT_TRUE(d.is_open());
  EXPECT_GE(d.poll_fd(), 0);
  const auto frames = mip_frames(5);
  testing::CollectingSink sink;
  d.note_bytes(frames, 1.0);
  d.decoder().feed(frames, 1.0, sink);
  EXPECT_EQ(d.bytes(), frames.size());
  EXPECT_EQ(d.counters().frames, 5u);
  // Bytes of another protocol, not decoding as MIP: the sniffer says what they look like.
  std::vector<std::uint8_t> xsens;
  for (int k = 0; k < 50; ++k) {
    ImuSample s;
    s.t_s = k * 0.01;
    s.gyro_rad_s = {0.1, 0, 0};
    s.accel_m_s2 = Eigen::Vector3d(0, 0, 9.81);
    xsens::encode_mtdata2(s, static_cast<std::uint16_t>(k), xsens);
  }
  d.note_bytes(xsens, 1.5);
  EXPECT_EQ(d.sniffed_protocol(0.5), "xsens");
  d.stop_sniffing();
  EXPECT_EQ(d.sniffed_protocol(0.5), "");

  d.close(10.0);
  EXPECT_FALSE(d.is_open());
  EXPECT_EQ(d.poll_fd(), -1);
  EXPECT_EQ(d.counters().frames, 5u) << "a closed connection's frames still count";
  EXPECT_FALSE(d.schedule().due(10.0));
  EXPECT_TRUE(d.schedule().due(10.0 + ReconnectSchedule::kFirstDelay_s));
  d.open();
  EXPECT_EQ(d.bytes(), 0u) << "counted per connection";
  d.decoder().feed(frames, 11.0, sink);
  EXPECT_EQ(d.counters().frames, 10u);
}

}  // namespace
}  // namespace imutrack::daemon
