// End to end through a pseudo-terminal, on both serial backends: the emulated IMU → the serial
// port → the decoder, clean, with corruption, and across an unplug and replug. This executable
// runs with the libserialport pty shim preloaded (see CMakeLists.txt), so the libserialport
// backend really opens the ptys.
#include <gtest/gtest.h>

#include <atomic>
#include <fstream>
#include <map>
#include <ostream>
#include <thread>

#include "imutrack/drivers/serial/byte_source.hpp"
#include "imutrack/drivers/serial/emulated_imu.hpp"
#include "imutrack/drivers/serial/serial_port.hpp"
#include "imutrack/drivers/timing/clockless_timing.hpp"
#include "imutrack/logs/io_error.hpp"
#include "support/decoder_harness.hpp"
#include "support/temp_dir.hpp"

namespace imutrack {
namespace {

std::vector<ImuSample> samples(std::size_t n) {
  std::vector<ImuSample> out(n);
  for (std::size_t k = 0; k < n; ++k) {
    out[k].t_s = 0.005 * static_cast<double>(k);
    out[k].gyro_rad_s = {0.001 * static_cast<double>(k), -0.5, 0.25};
    out[k].accel_m_s2 = Eigen::Vector3d(0.0, 0.0, 9.81);
  }
  return out;
}

struct Reader {
  std::unique_ptr<ByteSource> port;
  std::unique_ptr<Decoder> decoder = make_decoder("mip");
  testing::CollectingSink sink;
  int reconnects = 0;

  // Reads until `count` samples arrived, `seconds` passed, or the player finished and the line
  // went quiet. With `link`, reopens it after the device goes away, retrying every 20 ms.
  void read(std::size_t count, double seconds, SerialBackend backend, const std::string& link,
            const std::atomic<bool>& player_done) {
    std::vector<std::uint8_t> buffer(4096);
    const double deadline = host_monotonic_s() + seconds;
    while (sink.samples.size() < count && host_monotonic_s() < deadline) {
      if (!port) {
        try {
          port = open_serial_port(link, 115200, backend);
          ++reconnects;
        } catch (const IoError&) {
          std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
        continue;
      }
      const ReadResult r = port->read(buffer, 0.05);
      if (r.status == ReadResult::timeout && player_done) return;
      if (r.status == ReadResult::data) {
        decoder->feed(std::span(buffer).first(r.bytes), r.host_time_s, sink);
      } else if (r.status == ReadResult::gone || r.status == ReadResult::error) {
        ASSERT_FALSE(link.empty()) << "device went away: " << r.message;
        port.reset();
      }
    }
  }
};

}  // namespace

void PrintTo(SerialBackend b, std::ostream* os) {
  *os << (b == SerialBackend::termios ? "termios" : "libserialport");
}

namespace {

class SerialPty : public ::testing::TestWithParam<SerialBackend> {};

TEST_P(SerialPty, EmulatorToDecoderLosesNothing) {
  const auto sent = samples(300);
  EmulatorOptions options;
  options.protocol = "mip";
  options.speed = 10.0;
  EmulatedImu imu(options, sent);
  Reader reader;
  reader.port = open_serial_port(imu.device_path(), 115200, GetParam());
  EXPECT_NE(reader.port->describe().find(GetParam() == SerialBackend::termios ? "termios"
                                                                              : "libserialport"),
            std::string::npos)
      << reader.port->describe();
  EXPECT_EQ(reader.port->line_rate_baud(), 115200.0);  // the emulator paces what it sends
  std::atomic<bool> stop{false}, done{false};
  std::thread player([&] {
    imu.run(stop);
    done = true;
  });
  reader.read(sent.size(), 10.0, GetParam(), "", done);
  stop = true;
  player.join();
  ASSERT_EQ(reader.sink.samples.size(), sent.size());
  for (std::size_t k = 0; k < sent.size(); ++k) {
    EXPECT_NEAR(reader.sink.samples[k].imu.t_s, sent[k].t_s, 1e-9);
    EXPECT_NEAR(reader.sink.samples[k].imu.gyro_rad_s.x(), sent[k].gyro_rad_s.x(), 1e-7);
  }
  EXPECT_EQ(reader.decoder->counters().checksum_errors, 0u);
}

TEST_P(SerialPty, CorruptionCostsOnlyTheFramesItHits) {
  const auto sent = samples(400);
  EmulatorOptions options;
  options.protocol = "mip";
  options.speed = 10.0;
  options.corrupt_rate = 0.002;  // about one byte in 500: a frame in ten
  options.seed = 7;
  EmulatedImu imu(options, sent);
  Reader reader;
  reader.port = open_serial_port(imu.device_path(), 115200, GetParam());
  std::atomic<bool> stop{false}, done{false};
  std::thread player([&] {
    imu.run(stop);
    done = true;
  });
  reader.read(sent.size(), 4.0, GetParam(), "", done);
  stop = true;
  player.join();
  const auto& c = imu.counters();
  ASSERT_GT(c.bytes_corrupted, 10u);
  const auto& got = reader.sink.samples;
  EXPECT_GT(reader.decoder->counters().checksum_errors, 0u);
  // Each corrupted byte costs at most the frame it is in.
  EXPECT_GE(got.size(), sent.size() - c.bytes_corrupted);
  EXPECT_LT(got.size(), sent.size());
  // What arrives is exactly what was sent: no corrupted frame slipped through.
  std::map<double, double> by_time;
  for (const auto& s : sent) by_time[s.t_s] = s.gyro_rad_s.x();
  for (const auto& s : got) {
    const auto it = by_time.lower_bound(s.imu.t_s - 1e-9);
    ASSERT_NE(it, by_time.end());
    EXPECT_NEAR(it->first, s.imu.t_s, 1e-9);
    EXPECT_NEAR(it->second, s.imu.gyro_rad_s.x(), 1e-7);
  }
}

TEST_P(SerialPty, AnUnplugAndReplugOnTheSameLinkIsSurvived) {
  testing::TempDir dir;
  const auto sent = samples(600);  // 3 s of samples
  EmulatorOptions options;
  options.protocol = "mip";
  options.speed = 3.0;  // 1 s of playing
  options.link_path = dir.file("imu");
  options.disconnect_after_s = 0.3;
  options.reconnect_after_s = 0.2;
  EmulatedImu imu(options, sent);
  Reader reader;
  reader.port = open_serial_port(options.link_path, 115200, GetParam());
  std::atomic<bool> stop{false}, done{false};
  std::thread player([&] {
    imu.run(stop);
    done = true;
  });
  reader.read(sent.size(), 5.0, GetParam(), options.link_path, done);
  stop = true;
  player.join();
  EXPECT_EQ(imu.counters().disconnects, 1u);
  EXPECT_EQ(reader.reconnects, 1);
  // Samples before and after the replug arrive; at most the frames in flight at the unplug are
  // lost.
  const auto& got = reader.sink.samples;
  EXPECT_GE(got.size(), sent.size() - 30);
  EXPECT_NEAR(got.back().imu.t_s, sent.back().t_s, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(BothBackends, SerialPty,
                         ::testing::Values(SerialBackend::termios, SerialBackend::libserialport),
                         [](const auto& test_case) {
                           return test_case.param == SerialBackend::termios ? "termios"
                                                                            : "libserialport";
                         });

// A clockless sensor on a native UART (no adapter): a frame reaches the reader when its last byte
// has left, so its bytes, at the port's rate, date it back to when it began. (Written at once
// instead, as the emulator did, the text lines were dated 2.7 ms early.)
TEST(SerialPty, ANativePortsClocklessFramesAreDatedToWhenTheyBegan) {
  const auto sent = samples(600);  // 3 s at 200 Hz
  EmulatorOptions options;
  options.protocol = "ascii";
  options.baud = 115200;
  options.keep_true_times = true;
  EmulatedImu imu(options, sent);
  auto port = open_serial_port(imu.device_path(), 115200, SerialBackend::termios);
  ClocklessTiming timing;
  timing.set_line_rate(port->line_rate_baud());
  const auto decoder = make_decoder("ascii");
  testing::CollectingSink sink;
  std::atomic<bool> stop{false}, done{false};
  std::thread player([&] {
    imu.run(stop);
    done = true;
  });
  std::vector<std::uint8_t> buffer(4096);
  const double deadline = host_monotonic_s() + 10.0;
  while (sink.samples.size() < sent.size() && host_monotonic_s() < deadline) {
    const ReadResult r = port->read(buffer, 0.05);
    if (r.status == ReadResult::timeout && done) break;
    if (r.status == ReadResult::data) {
      timing.feed(*decoder, std::span(buffer).first(r.bytes), r.host_time_s, sink);
    }
  }
  stop = true;
  player.join();
  ASSERT_EQ(sink.samples.size(), sent.size());
  EXPECT_TRUE(timing.times_by_bytes());
  const std::vector<double>& truth = imu.true_times_s();
  std::vector<double> errors;  // s, after the first second
  for (std::size_t k = 200; k < sent.size(); ++k)
    errors.push_back(sink.samples[k].imu.t_s - truth[k]);
  std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
  const double median = errors[errors.size() / 2];
  EXPECT_GT(median, -0.3e-3);  // never before the sample was taken, but for the 3% UART margin
  EXPECT_LT(median, 0.5e-3);
}

TEST(SerialPort, OnlyAUartPacesTheBytes) {
  // A sysfs of four ports: a microcontroller's own USB (cdc_acm), WCH's CH9102 bridge (cdc_acm
  // too, but a UART), an FTDI bridge and a native UART. As in sysfs, a tty's device is a link to
  // its USB interface, whose parent holds the USB device's ids.
  testing::TempDir dir;
  const auto sysfs = dir.path() / "sys";
  const auto port = [&](const std::string& name, const std::string& driver,
                        const std::string& vendor) {
    const auto usb = sysfs / "devices/usb1" / name;
    std::filesystem::create_directories(usb / "1-1:1.0");
    std::ofstream(usb / "idVendor") << vendor << "\n";
    std::filesystem::create_directory_symlink(sysfs / "bus/drivers" / driver,
                                              usb / "1-1:1.0/driver");
    std::filesystem::create_directories(sysfs / "class/tty" / name);
    std::filesystem::create_directory_symlink(usb / "1-1:1.0",
                                              sysfs / "class/tty" / name / "device");
  };
  port("ttyACM3", "cdc_acm", "16c0");  // a Teensy
  port("ttyACM4", "cdc_acm", "1a86");  // a CH9102
  port("ttyUSB0", "ftdi_sio", "0403");
  port("ttyS4", "serial8250", "");
  EXPECT_FALSE(bytes_paced_by_baud("/dev/ttyACM3", sysfs.string()));
  EXPECT_TRUE(bytes_paced_by_baud("/dev/ttyACM4", sysfs.string()));
  EXPECT_TRUE(bytes_paced_by_baud("/dev/ttyUSB0", sysfs.string()));
  EXPECT_TRUE(bytes_paced_by_baud("/dev/ttyS4", sysfs.string()));
  EXPECT_TRUE(bytes_paced_by_baud("/dev/ttyUSB9", sysfs.string()));  // not in sysfs: trusted
  EXPECT_FALSE(bytes_paced_by_baud("/dev/rfcomm0", sysfs.string()));
  // A udev link (/dev/serial/by-id/...) is followed to the device it names.
  dir.write("ttyACM3", "");
  std::filesystem::create_symlink(dir.path() / "ttyACM3", dir.path() / "usb-Teensy-if00");
  EXPECT_FALSE(bytes_paced_by_baud(dir.file("usb-Teensy-if00"), sysfs.string()));
}

TEST(SerialPort, MissingPortsAndUsbIdentitiesAreReportedByName) {
  try {
    open_serial_port("/dev/imutrack-no-such-port", 115200);
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/imutrack-no-such-port: "), std::string::npos);
  }
  try {
    open_serial_port("usb:0403:6001:NOPE", 115200);
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("no serial port with that USB identity"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(open_serial_port("usb:zz:6001", 115200), IoError);
}

}  // namespace
}  // namespace imutrack
