// `imutrack probe` on emulated devices of every protocol, and on a port that sends noise.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <atomic>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "support/run_command.hpp"
#include "support/temp_dir.hpp"

namespace imutrack {
namespace {

TEST(ProbeCli, FindsEveryProtocolAndItsRateOnAnEmulatedDevice) {
  testing::TempDir dir;
  std::string log = "t_s,gx,gy,gz,ax,ay,az,mx,my,mz\n";
  for (int k = 0; k < 400; ++k) {
    log += std::to_string(k / 200.0) + ",0.1,0.02,-0.3,0.1,0.2,9.8,20,1,-40\n";  // 200 Hz
  }
  dir.write("log.csv", log);
  const std::string bin = IMUTRACK_BINARY;
  for (const std::string protocol : {"xsens", "mip", "vectornav", "witmotion", "ascii"}) {
    const std::string link = dir.file(protocol);
    const std::string script =
        bin + " emulate --loop --protocol " + protocol + " --from " + dir.file("log.csv") +
        " --link " + link + " >/dev/null 2>&1 & E=$!; sleep 0.3; " + bin + " probe --seconds 0.8 " +
        link + " >" + dir.file("out") + " 2>&1; S=$?; kill $E; wait $E; exit $S";
    EXPECT_EQ(std::system(script.c_str()) >> 8, 0) << protocol;
    const std::string out = testing::read_file(dir.file("out"));
    EXPECT_NE(out.find(link + ": " + protocol + " at 115200 baud"), std::string::npos) << out;
    const auto at = out.find(" samples/s");
    ASSERT_NE(at, std::string::npos) << out;
    const double rate = std::stod(out.substr(out.rfind(", ", at) + 2));
    EXPECT_NEAR(rate, 200.0, 10.0) << protocol << ": " << out;
    const bool clock = protocol == "xsens" || protocol == "mip" || protocol == "vectornav";
    EXPECT_NE(out.find(clock ? "with a device clock" : "no device clock (times from the bytes)"),
              std::string::npos)
        << out;
    EXPECT_NE(out.find("imutrack run --device " + link + " --protocol " + protocol),
              std::string::npos)
        << out;
  }
}

TEST(ProbeCli, SaysNothingIsRecognisedInNoise) {
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(::grantpt(master), 0);
  ASSERT_EQ(::unlockpt(master), 0);
  const std::string slave = ::ptsname(master);
  std::atomic<bool> stop{false};
  std::thread noise([&] {
    std::mt19937 rng(7);
    std::vector<unsigned char> bytes(256);
    while (!stop) {
      for (auto& b : bytes) b = static_cast<unsigned char>(rng());
      [[maybe_unused]] const ssize_t n = ::write(master, bytes.data(), bytes.size());
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
  const auto r = testing::run_imutrack("probe --seconds 0.8 " + slave);
  stop = true;
  noise.join();
  ::close(master);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find(slave + ": nothing recognised:"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace imutrack
