#include "common/rate_meter.h"

#include <gtest/gtest.h>

namespace mpdqn {
namespace {

TEST(RateMeter, AveragesOverTheWindow) {
  RateMeter m(5);
  const absl::Time t0 = absl::Now();
  for (int s = 0; s < 10; ++s) m.Add(100, t0 + absl::Seconds(s) + absl::Milliseconds(500));
  // At t0 + 10 s: the last 5 complete seconds held 100 each, the current partial second none.
  EXPECT_NEAR(m.PerSecond(t0 + absl::Seconds(10)), 100.0, 20.0);
  EXPECT_EQ(m.total(), 1000u);
  // Long idle: the rate decays to zero.
  EXPECT_EQ(m.PerSecond(t0 + absl::Seconds(100)), 0.0);
}

}  // namespace
}  // namespace mpdqn
