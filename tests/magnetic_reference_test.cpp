// MagneticReference alone: the first field is the reference, a disturbed one is refused and must
// agree again for mag_undisturbed_min_s, and a new field that agrees with itself while the sensor
// turns for mag_reject_max_s becomes the reference.
#include "imutrack/tracker/magnetic_reference.hpp"

#include <gtest/gtest.h>

#include "imutrack/tracker/estimate.hpp"

namespace imutrack {
namespace {

using Eigen::Vector3d;

constexpr double kBlockS = 0.04;
constexpr double kNorm = 50.0, kSinDip = 0.8;  // µT; a dip of 53°

struct Verdict {
  bool usable;
  std::uint32_t flags, events;
};

Verdict offer(const MagneticReference& ref, MagReferenceState& s, double norm, double sin_dip,
              const Vector3d& gyro) {
  Verdict v{false, 0, 0};
  v.usable = ref.usable(s, norm, sin_dip, gyro, kBlockS, v.flags, v.events);
  return v;
}

TEST(MagneticReference, ADisturbedFieldIsRefusedAndMustAgreeAgainForAWhile) {
  DriftCorrectionParams p;  // mag_norm_reject 0.1, mag_undisturbed_min_s 1
  const MagneticReference ref(p);
  MagneticReference tuned(p);
  tuned.set_interval(kBlockS);
  MagReferenceState s;
  MagneticReference::start(s, kNorm, kSinDip);
  EXPECT_TRUE(s.valid);
  const Vector3d still = Vector3d::Zero();
  EXPECT_TRUE(offer(tuned, s, kNorm, kSinDip, still).usable);
  // A magnet doubles the field for 2 s: refused, flagged.
  for (int k = 0; k < 50; ++k) {
    const Verdict v = offer(tuned, s, 2 * kNorm, kSinDip, still);
    EXPECT_FALSE(v.usable);
    EXPECT_EQ(v.flags, kStatusMagRejected);
  }
  // Back: refused until the low-passed field agrees and then for mag_undisturbed_min_s more.
  int waited = 0;
  while (!offer(tuned, s, kNorm, kSinDip, still).usable && waited < 1000) ++waited;
  EXPECT_GE(waited * kBlockS, p.mag_undisturbed_min_s);
  EXPECT_LT(waited * kBlockS, p.mag_undisturbed_min_s + 3 * p.tau_mag_test_s + 0.2);
  EXPECT_TRUE(ref.agrees_with(kNorm, kSinDip, 1.05 * kNorm, kSinDip));
  EXPECT_FALSE(ref.agrees_with(kNorm, kSinDip, 1.15 * kNorm, kSinDip));
}

TEST(MagneticReference, ANewFieldBecomesTheReferenceOnlyAfterTurningInIt) {
  DriftCorrectionParams p;
  p.mag_reject_max_s = 2.0;
  MagneticReference ref(p);
  ref.set_interval(kBlockS);
  const Vector3d turning(0, 0, 0.5), still = Vector3d::Zero();
  // The sensor carried into another room: a field 30% stronger, steady. Still, it stays refused.
  MagReferenceState held;
  MagneticReference::start(held, kNorm, kSinDip);
  for (int k = 0; k < 200; ++k) EXPECT_FALSE(offer(ref, held, 1.3 * kNorm, kSinDip, still).usable);
  // Turning in it for mag_reject_max_s: it is the field here, and becomes the reference.
  MagReferenceState moved;
  MagneticReference::start(moved, kNorm, kSinDip);
  int blocks = 0;
  Verdict v{false, 0, 0};
  while (!(v = offer(ref, moved, 1.3 * kNorm, kSinDip, turning)).usable && blocks < 1000) ++blocks;
  EXPECT_EQ(v.events, kStatusMagReferenceReset);
  EXPECT_NEAR(blocks * kBlockS, p.mag_reject_max_s, 2 * kBlockS);
  EXPECT_NEAR(moved.norm, 1.3 * kNorm, 1e-9);
}

}  // namespace
}  // namespace imutrack
