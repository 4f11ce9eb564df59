// The learner's parts without the service: the RateLimiter's ratio, threshold, back-pressure
// and free-running modes, and the CheckpointStore's atomic write, rotation and newest choice.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include "learner/service/checkpoint_store.h"
#include "learner/training/rate_limiter.h"

namespace mpdqn::learner {
namespace {

TEST(RateLimiter, OwesUpdatesAtTheRatioFromTheThresholdOn) {
  RateLimiter r({/*updates_per_transition=*/0.25, /*min_transitions=*/10});
  r.Inserted(9);
  EXPECT_FALSE(r.started());
  EXPECT_EQ(r.UpdatesOwed(), 0);
  r.Inserted(11);  // 20 transitions: floor((20 − 10 + 1) · 0.25) = 2
  EXPECT_EQ(r.UpdatesOwed(), 2);
  r.Updated();
  r.Updated();
  EXPECT_EQ(r.UpdatesOwed(), 0);
  EXPECT_DOUBLE_EQ(r.updates_per_insert(), 2.0 / 20);
  r.Inserted(2);  // 22: floor(13 · 0.25) = 3
  EXPECT_EQ(r.UpdatesOwed(), 1);
  // The reference's ratio: one update per transition from the threshold on, the first with
  // the threshold's own transition.
  RateLimiter one({1.0, 128});
  one.Inserted(127);
  EXPECT_EQ(one.UpdatesOwed(), 0);
  one.Inserted(1);
  EXPECT_EQ(one.UpdatesOwed(), 1);
  // More than one update per transition.
  RateLimiter four({4.0, 1});
  four.Inserted(3);
  EXPECT_EQ(four.UpdatesOwed(), 12);
}

TEST(RateLimiter, HoldsInsertsBackWhileTheBacklogIsTooLong) {
  RateLimiter r({1.0, 1, /*free_running=*/false, /*max_backlog=*/5});
  r.Inserted(5);
  EXPECT_TRUE(r.CanInsert());  // 5 owed
  r.Inserted(1);
  EXPECT_FALSE(r.CanInsert());  // 6 owed
  r.Updated();
  EXPECT_TRUE(r.CanInsert());
  RateLimiter never({1.0, 1, false, /*max_backlog=*/0});
  never.Inserted(1000000);
  EXPECT_TRUE(never.CanInsert());
}

TEST(RateLimiter, FreeRunningAlwaysOwesOneOnceStarted) {
  RateLimiter r({1.0, 100, /*free_running=*/true, /*max_backlog=*/1});
  r.Inserted(99);
  EXPECT_EQ(r.UpdatesOwed(), 0);
  r.Inserted(1);
  for (int i = 0; i < 1000; ++i) {
    EXPECT_EQ(r.UpdatesOwed(), 1);
    r.Updated();
  }
  EXPECT_TRUE(r.CanInsert());
}

TEST(RateLimiter, RestartForgetsLoadedUpdates) {
  RateLimiter r({1.0, 1});
  r.Inserted(10);
  for (int i = 0; i < 10; ++i) r.Updated();
  EXPECT_EQ(r.UpdatesOwed(), 0);
  r.RestartUpdates();
  EXPECT_EQ(r.UpdatesOwed(), 10);
}

TEST(RateLimiter, ConfigIsValidated) {
  EXPECT_TRUE(RateLimiterConfig{}.Validate().ok());
  EXPECT_FALSE((RateLimiterConfig{0.0, 1}).Validate().ok());
  EXPECT_FALSE((RateLimiterConfig{-1.0, 1}).Validate().ok());
  EXPECT_FALSE((RateLimiterConfig{1.0, 0}).Validate().ok());
  EXPECT_FALSE((RateLimiterConfig{1.0, 1, false, -1}).Validate().ok());
}

class CheckpointStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("mpdqn_ckpt_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  static absl::Status SaveText(const std::string& path, const std::string& text) {
    std::ofstream(path) << text;
    return absl::OkStatus();
  }
  std::vector<std::string> Files() const {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(dir_)) {
      names.push_back(e.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
  }
  std::filesystem::path dir_;
};

TEST_F(CheckpointStoreTest, WritesAtomicallyKeepsTheNewestNAndReadsMetadataBack) {
  CheckpointStore store(dir_.string(), 2);
  EXPECT_EQ(store.Newest().status().code(), absl::StatusCode::kNotFound);
  for (int64_t u : {100, 200, 300}) {
    auto path = store.Write(u, [&](const std::string& tmp) { return SaveText(tmp, "w" + std::to_string(u)); },
                            {{"global_episodes", std::to_string(u / 10)}});
    ASSERT_TRUE(path.ok()) << path.status();
    EXPECT_EQ(*path, (dir_ / ("checkpoint-" + std::to_string(u) + ".pt")).string());
  }
  EXPECT_EQ(Files(), (std::vector<std::string>{"checkpoint-200.pt", "checkpoint-200.pt.meta",
                                               "checkpoint-300.pt", "checkpoint-300.pt.meta"}));
  auto newest = store.Newest();
  ASSERT_TRUE(newest.ok()) << newest.status();
  EXPECT_EQ(newest->updates, 300);
  EXPECT_EQ(newest->metadata.at("global_episodes"), "30");
  std::ifstream in(newest->path);
  std::string text;
  in >> text;
  EXPECT_EQ(text, "w300");
}

// A saver that fails (or a crash while saving) leaves the earlier checkpoints as they were; a
// stray temporary file is never taken for a checkpoint.
TEST_F(CheckpointStoreTest, AFailedSaveLeavesTheEarlierCheckpoints) {
  CheckpointStore store(dir_.string(), 3);
  ASSERT_TRUE(store.Write(10, [&](const std::string& t) { return SaveText(t, "a"); }, {}).ok());
  auto failed = store.Write(
      20,
      [&](const std::string& t) {
        (void)SaveText(t, "half");
        return absl::InternalError("disk full");
      },
      {});
  EXPECT_EQ(failed.status().code(), absl::StatusCode::kInternal);
  auto newest = store.Newest();
  ASSERT_TRUE(newest.ok());
  EXPECT_EQ(newest->updates, 10);
  EXPECT_TRUE(newest->metadata.empty());
  // Other names in the directory are not checkpoints.
  SaveText((dir_ / "notes.pt").string(), "x").IgnoreError();
  SaveText((dir_ / "checkpoint-x.pt").string(), "x").IgnoreError();
  EXPECT_EQ(store.Newest()->updates, 10);
}

TEST_F(CheckpointStoreTest, NewestIsTheLastWrittenNotTheLargestCount) {
  CheckpointStore store(dir_.string(), 5);
  ASSERT_TRUE(store.Write(5000, [&](const std::string& t) { return SaveText(t, "old"); }, {}).ok());
  // A fresh run into the same directory: fewer updates, written later.
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(store.Write(50, [&](const std::string& t) { return SaveText(t, "new"); }, {}).ok());
  EXPECT_EQ(store.Newest()->updates, 50);
}

TEST_F(CheckpointStoreTest, NoDirectoryIsAnError) {
  CheckpointStore store("", 3);
  EXPECT_EQ(store.Write(1, [](const std::string&) { return absl::OkStatus(); }, {}).status().code(),
            absl::StatusCode::kFailedPrecondition);
}

}  // namespace
}  // namespace mpdqn::learner
