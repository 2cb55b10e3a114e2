// TopicClock: the header stamps while they hold, the receive times from the first stamp that is
// zero or goes back, continuous across the switch, and what the time line says of it.
#include "imutrack/bags/topic_clock.hpp"

#include <gtest/gtest.h>

namespace imutrack::bags {
namespace {

constexpr std::int64_t kStart = 1'700'000'000'000'000'000;  // ns since the epoch
constexpr std::int64_t kLate = 250'000;                     // receive times 0.25 ms late
const std::array<std::string, 2> kNames{"/imu", "/mag"};

std::uint64_t received(std::int64_t stamp_ns) {
  return static_cast<std::uint64_t>(stamp_ns + kLate);
}

TEST(TopicClock, GoodStampsAreTheTimes) {
  TopicClock clock;
  for (int k = 0; k < 5; ++k) {
    const std::int64_t t = kStart + k * 1'000'000;
    EXPECT_EQ(clock.time_ns(TopicClock::imu, Stamp{t}, received(t)), t);
    EXPECT_EQ(clock.time_ns(TopicClock::magnetometer, Stamp{t}, received(t)), t);
  }
  EXPECT_FALSE(clock.on_receive_times());
  EXPECT_EQ(clock.describe(kNames), "the header stamps");
}

TEST(TopicClock, ZeroStampsFromTheStartAreTheReceiveTimesUnshifted) {
  TopicClock clock;
  EXPECT_EQ(clock.time_ns(TopicClock::imu, Stamp{0}, 5000), 5000);
  EXPECT_EQ(clock.time_ns(TopicClock::magnetometer, Stamp{0}, 5100), 5100);
  EXPECT_EQ(clock.time_ns(TopicClock::imu, Stamp{0}, 6000), 6000);
  EXPECT_TRUE(clock.receive_times_throughout());
  EXPECT_EQ(clock.describe(kNames),
            "the recorder's receive times, not the header stamps (/imu's message 1 has a zero "
            "stamp)");
}

TEST(TopicClock, AStampBackInTimeSwitchesWithoutAJump) {
  TopicClock clock;
  const std::int64_t step_ns = 1'000'000'000;  // the device clock steps 1 s back at k = 3
  for (int k = 0; k < 6; ++k) {
    const std::int64_t truth = kStart + k * 1'000'000;
    const std::int64_t stamp = k >= 3 ? truth - step_ns : truth;
    // Each time is the true one: the stamps up to the step, then the receive times shifted to
    // continue from the last stamp (their 0.25 ms lateness taken out with it).
    EXPECT_EQ(clock.time_ns(TopicClock::imu, Stamp{stamp}, received(truth)), truth) << k;
  }
  EXPECT_TRUE(clock.on_receive_times());
  EXPECT_FALSE(clock.receive_times_throughout());
  EXPECT_EQ(clock.describe(kNames),
            "the header stamps for /imu's first 3 messages, then the recorder's receive times, "
            "continuing from them (/imu's message 4's stamp goes back in time)");
}

TEST(TopicClock, EitherTopicsBadStampSwitchesBoth) {
  TopicClock clock;
  EXPECT_EQ(clock.time_ns(TopicClock::imu, Stamp{kStart}, received(kStart)), kStart);
  // The magnetometer's first stamp is zero: from here both topics go by their receive times.
  EXPECT_EQ(clock.time_ns(TopicClock::magnetometer, Stamp{0}, received(kStart + 10)), kStart + 10);
  EXPECT_EQ(clock.time_ns(TopicClock::imu, Stamp{kStart + 1000}, received(kStart + 1000)),
            kStart + 1000);
  EXPECT_EQ(clock.describe(kNames),
            "the header stamps for /imu's first 1 messages, then the recorder's receive times, "
            "continuing from them (/mag's message 1 has a zero stamp)");
}

TEST(TopicClock, RepeatedStampsAreNotBackInTime) {
  TopicClock clock;
  clock.time_ns(TopicClock::imu, Stamp{kStart}, received(kStart));
  clock.time_ns(TopicClock::imu, Stamp{kStart}, received(kStart + 1));
  EXPECT_FALSE(clock.on_receive_times());
}

}  // namespace
}  // namespace imutrack::bags
