// NumpyRandomState and SHA-512 unit tests. Bit-exactness against NumPy itself is covered by
// the domain parity tests (every golden draw); these check the pieces in isolation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "common/numpy_random.h"

namespace mpdqn {
namespace {

std::string Hex(const std::vector<uint8_t>& bytes) {
  std::string out;
  char buf[3];
  for (uint8_t b : bytes) {
    std::snprintf(buf, sizeof(buf), "%02x", b);
    out += buf;
  }
  return out;
}

TEST(Sha512, KnownVectors) {
  EXPECT_EQ(Hex(Sha512("abc", 3)),
            "ddaf35a193617abacc417349ae20413112e6fa4e89a97ea20a9eeee64b55d39a"
            "2192992a274fc1a836ba3c23a3feebbd454d4423643ce80e2a9ac94fa54ca49f");
  EXPECT_EQ(Hex(Sha512("", 0)),
            "cf83e1357eefb8bdf1542850d66d8007d620e4050b5715dc83f4a921d36ce9ce"
            "47d0d13c5d85f2b0ff8318d2877eec2f63b931bd47417a81a538327af927da3e");
  // Two-block message (112 bytes of input forces a second padding block).
  const std::string long_msg(112, 'a');
  EXPECT_EQ(Hex(Sha512(long_msg.data(), long_msg.size())).size(), 128u);
}

TEST(NumpyRandomState, GymSeedKeyHasOneOrTwoWords) {
  for (uint64_t seed : {0ull, 1ull, 42ull, 1000ull, 18446744073709551615ull}) {
    auto key = NumpyRandomState::GymSeedKey(seed);
    EXPECT_GE(key.size(), 1u);
    EXPECT_LE(key.size(), 2u);
  }
  EXPECT_NE(NumpyRandomState::GymSeedKey(1), NumpyRandomState::GymSeedKey(2));
}

TEST(NumpyRandomState, SameKeySameStreamDifferentKeyDifferentStream) {
  NumpyRandomState a, b, c;
  a.SeedByArray({1, 2});
  b.SeedByArray({1, 2});
  c.SeedByArray({1, 3});
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const double x = a.RandomSample();
    EXPECT_EQ(x, b.RandomSample());
    differs |= x != c.RandomSample();
  }
  EXPECT_TRUE(differs);
}

TEST(NumpyRandomState, ReseedingClearsTheCachedGaussian) {
  NumpyRandomState a, b;
  a.SeedByArray({7});
  b.SeedByArray({7});
  a.StandardNormal();  // leaves a cached value in a
  a.SeedByArray({7});
  for (int i = 0; i < 10; ++i) EXPECT_EQ(a.StandardNormal(), b.StandardNormal());
}

TEST(NumpyRandomState, DrawsHaveTheRightDistributions) {
  // 200k draws: mean/variance within ~5 standard errors of the truth.
  NumpyRandomState r;
  r.SeedByArray({123});
  constexpr int kN = 200000;
  double s = 0, s2 = 0, u = 0;
  for (int i = 0; i < kN; ++i) {
    const double x = r.Normal(1.0, 2.0);
    s += x;
    s2 += x * x;
    const double y = r.Uniform(-3.0, 5.0);
    ASSERT_GE(y, -3.0);
    ASSERT_LT(y, 5.0);
    u += y;
  }
  const double mean = s / kN, var = s2 / kN - mean * mean;
  EXPECT_NEAR(mean, 1.0, 5 * 2.0 / std::sqrt(kN));
  EXPECT_NEAR(var, 4.0, 5 * 4.0 * std::sqrt(2.0 / kN));
  EXPECT_NEAR(u / kN, 1.0, 5 * (8.0 / std::sqrt(12.0)) / std::sqrt(kN));
}

}  // namespace
}  // namespace mpdqn
