// The rate ?DEVICE reports: samples over the last whole window of at least a second.
#include "imutrack/daemon/rate_meter.hpp"

#include <gtest/gtest.h>

namespace imutrack::daemon {
namespace {

TEST(RateMeter, CountsOverWholeWindowsAndFollowsAChangeWithinTwo) {
  RateMeter m;
  m.start(10.0);
  for (int k = 1; k < 100; ++k) m.add(10.0 + k * 0.01);
  EXPECT_EQ(m.rate_hz(), 0.0) << "no window has ended yet";
  m.add(11.0);  // the 100th sample, a second after the start
  EXPECT_NEAR(m.rate_hz(), 100.0, 1e-9);
  // The device drops to 50 Hz: the next window, a second long, says so.
  for (int k = 1; k <= 50; ++k) m.add(11.0 + k * 0.02);
  EXPECT_NEAR(m.rate_hz(), 50.0, 1e-9);
  // Bursts (an adapter delivering ten at once every 0.1 s) average out over the window.
  for (int burst = 1; burst <= 10; ++burst) {
    for (int k = 0; k < 10; ++k) m.add(12.0 + burst * 0.1);
  }
  EXPECT_NEAR(m.rate_hz(), 91.0 / 1.0, 1e-6);  // the window closed at the tenth burst's first
}

}  // namespace
}  // namespace imutrack::daemon
