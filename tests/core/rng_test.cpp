#include "core/rng.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace valvesim {
namespace {

TEST(Rng, SameSeedAndStreamGiveTheSameSequence) {
  Rng a(42, "dvl");
  Rng b(42, "dvl");
  for (int i = 0; i < 100; ++i) ASSERT_EQ(a.NextU64(), b.NextU64());
}

TEST(Rng, StreamsAndSeedsAreIndependent) {
  Rng a(42, "dvl");
  Rng b(42, "imu");
  Rng c(43, "dvl");
  int same_ab = 0;
  int same_ac = 0;
  for (int i = 0; i < 100; ++i) {
    const auto x = a.NextU64();
    same_ab += x == b.NextU64();
    same_ac += x == c.NextU64();
  }
  EXPECT_EQ(same_ab, 0);
  EXPECT_EQ(same_ac, 0);
}

TEST(Rng, KnownValuesArePortable) {
  // Pinned outputs: a change here silently changes every seeded result of every user.
  Rng rng(1, "portable");
  EXPECT_EQ(rng.NextU64(), 0x69A388ADCD7C0F96ull);
  EXPECT_EQ(rng.NextU64(), 0x6CF379C57857905Eull);
  EXPECT_DOUBLE_EQ(rng.Normal(), -0.59399051177694107);
  EXPECT_EQ(StableHash(""), 0xCBF29CE484222325ull);  // FNV-1a 64 reference values
  EXPECT_EQ(StableHash("a"), 0xAF63DC4C8601EC8Cull);
}

TEST(Rng, UniformAndNormalMoments) {
  Rng rng(3, "moments");
  const int n = 200000;
  double su = 0, su2 = 0, sn = 0, sn2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    su += u;
    su2 += u * u;
    const double z = rng.Normal();
    sn += z;
    sn2 += z * z;
  }
  EXPECT_NEAR(su / n, 0.5, 0.005);
  EXPECT_NEAR(su2 / n - 0.25, 1.0 / 12.0, 0.005);  // E[u^2] - E[u]^2
  EXPECT_NEAR(sn / n, 0.0, 0.01);
  EXPECT_NEAR(sn2 / n, 1.0, 0.01);
}

TEST(Rng, UniformIndexCoversTheRangeEvenly) {
  Rng rng(5, "index");
  std::vector<int> counts(7, 0);
  for (int i = 0; i < 70000; ++i) ++counts[rng.UniformIndex(7)];
  for (int c : counts) EXPECT_NEAR(c, 10000, 400);
}

}  // namespace
}  // namespace valvesim
