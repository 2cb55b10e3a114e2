// When the daemon tries its device again: at once, then after delays that double up to the cap,
// and from the first delay again after a success.
#include "imutrack/daemon/reconnect_schedule.hpp"

#include <gtest/gtest.h>

namespace imutrack::daemon {
namespace {

TEST(ReconnectSchedule, DelaysDoubleUpToTheCapAndASuccessStartsThemAgain) {
  ReconnectSchedule r(0.5);
  EXPECT_TRUE(r.due(0.0));  // the first attempt at once
  EXPECT_TRUE(r.failed(0.0, "no such port"));
  EXPECT_DOUBLE_EQ(r.next_attempt_s(), 0.1);
  EXPECT_FALSE(r.due(0.099));
  EXPECT_TRUE(r.due(0.1));
  // The same error again is not news; each failure doubles the next delay, up to 0.5 s.
  EXPECT_FALSE(r.failed(0.1, "no such port"));
  EXPECT_DOUBLE_EQ(r.next_attempt_s(), 0.1 + 0.2);
  r.failed(0.3, "no such port");
  EXPECT_DOUBLE_EQ(r.next_attempt_s(), 0.3 + 0.4);
  r.failed(0.7, "no such port");
  EXPECT_DOUBLE_EQ(r.next_attempt_s(), 0.7 + 0.5);
  EXPECT_TRUE(r.failed(1.2, "permission denied"));  // another error is said
  EXPECT_DOUBLE_EQ(r.next_attempt_s(), 1.2 + 0.5);
  EXPECT_EQ(r.last_error(), "permission denied");

  EXPECT_FALSE(r.connected());  // the first connection is not a reconnection
  EXPECT_TRUE(r.ever_connected());
  EXPECT_EQ(r.last_error(), "");
  EXPECT_EQ(r.reconnects(), 0u);
  r.lost(5.0);  // unplugged: the first delay again
  EXPECT_DOUBLE_EQ(r.next_attempt_s(), 5.1);
  EXPECT_TRUE(r.connected());
  EXPECT_EQ(r.reconnects(), 1u);
}

}  // namespace
}  // namespace imutrack::daemon
