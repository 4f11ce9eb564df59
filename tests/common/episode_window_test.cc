// EpisodeWindow: the last-N figures every role reports, against values worked out by hand.
#include "common/episode_window.h"

#include <gtest/gtest.h>

namespace mpdqn {
namespace {

TEST(EpisodeWindow, KeepsTheLastNAndAveragesThem) {
  EpisodeWindow w(3);
  EXPECT_TRUE(w.empty());
  EXPECT_EQ(w.mean_return(), 0.0);
  EXPECT_EQ(w.p_goal(), 0.0);
  EXPECT_EQ(w.steps_to_goal(), 0.0);
  w.Add(1.0, true, 10);
  w.Add(2.0, false, 99);
  w.Add(3.0, true, 20);
  EXPECT_DOUBLE_EQ(w.mean_return(), 2.0);
  EXPECT_DOUBLE_EQ(w.p_goal(), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(w.steps_to_goal(), 15.0);  // goal episodes only
  w.Add(6.0, false, 5);                        // the first one leaves
  EXPECT_EQ(w.size(), 3u);
  EXPECT_DOUBLE_EQ(w.mean_return(), 11.0 / 3.0);
  EXPECT_DOUBLE_EQ(w.p_goal(), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(w.steps_to_goal(), 20.0);
}

}  // namespace
}  // namespace mpdqn
