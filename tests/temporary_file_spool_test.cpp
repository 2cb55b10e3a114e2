// --offline's temporary file: what goes in comes back, block by block in any order, and the file
// is never seen in its folder (unlinked as soon as it is made).
#include "imutrack/replay/temporary_file_spool.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "imutrack/logs/io_error.hpp"
#include "support/temp_dir.hpp"

namespace imutrack {
namespace {

std::vector<SpooledSample> numbered(std::size_t first, std::size_t n) {
  std::vector<SpooledSample> samples(n);
  for (std::size_t k = 0; k < n; ++k) {
    samples[k].t_s = static_cast<double>(first + k) * 0.01;
    samples[k].gyro_rad_s = {static_cast<float>(first + k), 2, 3};
    samples[k].status = static_cast<std::uint32_t>(first + k);
  }
  return samples;
}

TEST(TemporaryFileSpool, GivesBackWhatWasAppendedAndRewritten) {
  const testing::TempDir dir;
  TemporaryFileSpool spool(dir.path().string());
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));  // unlinked at once
  spool.append(numbered(0, 4096));
  spool.append(numbered(4096, 100));
  ASSERT_EQ(spool.size(), 4196u);
  std::vector<SpooledSample> later = numbered(4000, 150);
  for (SpooledSample& s : later) s.bias_sigma_rad_s = 0.5f;
  spool.write(4000, later);

  std::vector<SpooledSample> back(4196);
  spool.read(0, back);
  for (std::size_t k = 0; k < back.size(); ++k) {
    ASSERT_EQ(back[k].status, k);
    ASSERT_EQ(back[k].t_s, static_cast<double>(k) * 0.01);
    ASSERT_EQ(back[k].gyro_rad_s[0], static_cast<float>(k));
    ASSERT_EQ(back[k].bias_sigma_rad_s, k >= 4000 && k < 4150 ? 0.5f : 0.0f) << k;
  }
  std::vector<SpooledSample> middle(10);
  spool.read(4190, std::span(middle).first(6));
  EXPECT_EQ(middle[5].status, 4195u);
}

TEST(TemporaryFileSpool, AFolderItCannotUseIsNamed) {
  const testing::TempDir dir;
  const std::string missing = dir.file("not-there");
  try {
    TemporaryFileSpool spool(missing);
    FAIL() << "made a file in a missing folder";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()),
              missing +
                  ": the offline smoother's temporary file ($TMPDIR, else /tmp): cannot "
                  "make it: No such file or directory");
  }
}

}  // namespace
}  // namespace imutrack
