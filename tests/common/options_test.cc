#include "common/options.h"

#include <gtest/gtest.h>

namespace mpdqn {
namespace {

TEST(OptionReader, ReadsTypedValuesWithDefaults) {
  OptionMap m = {{"a", "true"}, {"n", "5"}, {"x", "0.25"}};
  OptionReader r(m);
  EXPECT_TRUE(r.Bool("a", false).value());
  EXPECT_FALSE(r.Bool("missing", false).value());
  EXPECT_EQ(r.Int("n", 1, 0, 10).value(), 5);
  EXPECT_EQ(r.Double("x", 1.0, 0.0, 1.0).value(), 0.25);
  EXPECT_TRUE(r.CheckAllUsed().ok());
  EXPECT_EQ(r.resolved().at("missing"), "false");
}

TEST(OptionReader, RejectsBadValuesAndUnknownKeys) {
  OptionMap m = {{"a", "maybe"}, {"n", "50"}, {"x", "nan"}, {"typo", "1"}};
  OptionReader r(m);
  EXPECT_EQ(r.Bool("a", false).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(r.Int("n", 1, 0, 10).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(r.Double("x", 1.0, 0.0, 1.0).status().code(), absl::StatusCode::kInvalidArgument);
  absl::Status s = r.CheckAllUsed();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("typo"), std::string::npos);
}

}  // namespace
}  // namespace mpdqn
