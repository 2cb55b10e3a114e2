// Reading ahead on a thread changes nothing a consumer sees: the same samples in the same order,
// the source's error where the source raised it, its cut last row, and no hang when the
// consumer stops early.
#include "imutrack/replay/prefetching_sample_source.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>

namespace imutrack {
namespace {

// Samples 0, 1, 2, ... (t_s = index); throws at `fail_at` when set, else ends at `count`.
class CountingSource final : public SampleSource {
 public:
  CountingSource(std::size_t count, std::size_t fail_at) : count_(count), fail_at_(fail_at) {}
  bool next(ImuSample& s) override {
    if (n_ == fail_at_) throw std::runtime_error("row " + std::to_string(n_) + " is bad");
    if (n_ == count_) return false;
    s = ImuSample{};
    s.t_s = static_cast<double>(n_);
    s.gyro_rad_s.x() = static_cast<double>(n_++);
    return true;
  }
  std::string cut_last_row() const override { return "cut at the end"; }
  std::string columns_note() const override { return "t=time [s]"; }

 private:
  std::size_t n_ = 0, count_, fail_at_;
};

TEST(PrefetchingSampleSource, HandsOutTheSourcesSamplesInOrder) {
  PrefetchingSampleSource source(std::make_unique<CountingSource>(10007, SIZE_MAX), 64, 3);
  EXPECT_EQ(source.columns_note(), "t=time [s]");
  ImuSample s;
  std::size_t n = 0;
  while (source.next(s)) {
    ASSERT_EQ(s.t_s, static_cast<double>(n));
    ASSERT_EQ(s.gyro_rad_s.x(), static_cast<double>(n));
    ++n;
  }
  EXPECT_EQ(n, 10007u);
  EXPECT_FALSE(source.next(s));
  EXPECT_EQ(source.cut_last_row(), "cut at the end");
}

TEST(PrefetchingSampleSource, AnErrorComesAfterEverySampleBeforeIt) {
  PrefetchingSampleSource source(std::make_unique<CountingSource>(10000, 777), 100, 2);
  ImuSample s;
  std::size_t n = 0;
  try {
    while (source.next(s)) ++n;
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "row 777 is bad");
  }
  EXPECT_EQ(n, 777u);
}

TEST(PrefetchingSampleSource, AConsumerThatStopsEarlyDoesNotHang) {
  for (int round = 0; round < 20; ++round) {
    PrefetchingSampleSource source(std::make_unique<CountingSource>(1000000, SIZE_MAX), 256, 2);
    ImuSample s;
    ASSERT_TRUE(source.next(s));
  }  // each destructor stops its reader
}

}  // namespace
}  // namespace imutrack
