// The Learner's parts, each on its own with no gRPC and no update thread: EpisodeIntake (limits,
// checks, de-duplication, the journal, the order of insertion), PolicyPublisher (finite
// weights, one conversion per version), LearnerStats (the actor table, refusals, windows) and
// Recovery (checkpoint and journal written and read back, with a fake loader).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/wire/episode_wire.h"
#include "common/wire/policy_wire.h"
#include "learner/service/episode_intake.h"
#include "learner/service/learner_api.h"
#include "learner/service/learner_stats.h"
#include "learner/service/policy_publisher.h"
#include "learner/service/recovery.h"
#include "tests/learner/learner_test_util.h"
#include "tests/testing/status_matchers.h"

namespace mpdqn::learner {
namespace {

using ::mpdqn::testing::IsOk;
using ::mpdqn::testing::StatusIs;
using ::testing::HasSubstr;

EpisodeLimits PlatformLimits() {
  EpisodeLimits l;
  l.observation_size = 9;
  l.parameter_size = 3;
  l.num_actions = 3;
  l.max_length = 200;
  return l;
}

v1::SubmitEpisodesRequest Request(uint64_t stream, uint64_t sequence, int episodes,
                                  int length = 4) {
  v1::SubmitEpisodesRequest r;
  r.set_actor_id("a");
  r.set_stream_id(stream);
  r.set_sequence(sequence);
  for (int i = 0; i < episodes; ++i) {
    EpisodeToProto(PlatformEpisode(length, 0.01f * static_cast<float>(sequence)), r.add_episodes());
  }
  return r;
}

// Records what an intake hands over for insertion: (episode length, steps, ended) in order.
struct Recorder {
  std::vector<std::tuple<int64_t, bool, bool>> seen;
  EpisodeIntake::Inserter inserter() {
    return [this](const std::vector<Insertion>& insertions) {
      for (const Insertion& i : insertions) {
        seen.emplace_back(i.episode.episode().length(), i.steps, i.ended);
      }
    };
  }
};

class Intake : public TempDir {
 protected:
  EpisodeChecker checker_{PlatformLimits()};
  EpisodeIntake intake_{&checker_, OpenEpisodesConfig{200, true}, /*per_step=*/false};
  Recorder recorder_;
  absl::StatusOr<EpisodeIntake::Accepted> Submit(const v1::SubmitEpisodesRequest& r,
                                                 std::string* kind) {
    absl::StatusOr<CheckedRequest> checked = intake_.Check("a", r, kind);
    if (!checked.ok()) return checked.status();
    return intake_.Accept("a", r, *checked, recorder_.inserter(), kind);
  }
};

TEST_F(Intake, CheckRefusesOversizedRequestsAndBadEpisodesWithTheirKind) {
  std::string kind;
  EXPECT_THAT(intake_.Check(std::string(129, 'x'), Request(1, 1, 1), &kind),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("actor_id")));
  EXPECT_EQ(kind, "bad_actor_id");
  EXPECT_THAT(intake_.Check("a", Request(1, 1, 0), &kind),
              StatusIs(absl::StatusCode::kInvalidArgument));
  EXPECT_EQ(kind, "request_size");
  v1::SubmitEpisodesRequest eval = Request(1, 1, 1);
  eval.set_evaluation(true);
  eval.mutable_episodes(0)->set_episode_key(7);
  EXPECT_THAT(intake_.Check("a", eval, &kind), StatusIs(absl::StatusCode::kInvalidArgument));
  EXPECT_EQ(kind, "episode_piece");
  v1::SubmitEpisodesRequest bad = Request(1, 1, 2);
  bad.mutable_episodes(1)->set_actions(0, 9);  // outside the 3 actions
  EXPECT_THAT(intake_.Check("a", bad, &kind),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("episode 1")));
  EXPECT_THAT(intake_.Check("a", Request(1, 1, 2), &kind), IsOk());
}

TEST(IntakeNames, AClientWithoutAnIdGetsOneStableNamePerStream) {
  v1::SubmitEpisodesRequest r;
  r.set_actor_id("actor-7");
  r.set_stream_id(0xabc);
  EXPECT_EQ(ActorIdOf(r), "actor-7");
  r.clear_actor_id();
  EXPECT_EQ(ActorIdOf(r), "anonymous-abc") << "the same on every reconnect";
  r.set_stream_id(0);
  EXPECT_EQ(ActorIdOf(r), "anonymous");
}

TEST_F(Intake, AcceptInsertsInOrderCountsAndAcknowledgesAResendWithoutStoringIt) {
  std::string kind;
  ASSERT_OK_AND_ASSIGN(auto first, Submit(Request(5, 1, 2, 3), &kind));
  EXPECT_FALSE(first.duplicate);
  ASSERT_EQ(first.stored.size(), 2u);
  EXPECT_TRUE(first.stored[0].ends && first.stored[0].whole);
  ASSERT_OK_AND_ASSIGN(auto second, Submit(Request(5, 2, 1, 6), &kind));
  ASSERT_OK_AND_ASSIGN(auto resent, Submit(Request(5, 2, 1, 6), &kind));
  EXPECT_TRUE(resent.duplicate);
  using Seen = std::tuple<int64_t, bool, bool>;
  EXPECT_EQ(recorder_.seen, (std::vector<Seen>{{3, false, true}, {3, false, true}, {6, false, true}}));
  EXPECT_EQ(intake_.global_episodes(), 3u);
  EXPECT_EQ(intake_.steps_received(), 12u);
  // A new stream of the same actor is not a resend.
  ASSERT_OK_AND_ASSIGN(auto other, Submit(Request(6, 1, 1), &kind));
  EXPECT_FALSE(other.duplicate);
  EXPECT_EQ(intake_.global_episodes(), 4u);
}

TEST_F(Intake, PiecesAreInsertedWholeWhenTheLastArrives) {
  std::string kind;
  const Episode whole = PlatformEpisode(6, 0.5f);
  v1::SubmitEpisodesRequest first = Request(3, 1, 0), last = Request(3, 2, 0);
  // Steps 0-2 (not terminal), then 3-5.
  Episode a = whole, b = whole;
  a.observations.resize(4 * 9);
  a.actions.resize(3);
  a.params.resize(9);
  a.rewards.resize(3);
  a.terminal = false;
  b.observations.erase(b.observations.begin(), b.observations.begin() + 3 * 9);
  b.actions.erase(b.actions.begin(), b.actions.begin() + 3);
  b.params.erase(b.params.begin(), b.params.begin() + 9);
  b.rewards.erase(b.rewards.begin(), b.rewards.begin() + 3);
  v1::EpisodeData* da = first.add_episodes();
  EpisodeToProto(a, da);
  da->set_episode_key(11);
  da->set_continues(true);
  v1::EpisodeData* db = last.add_episodes();
  EpisodeToProto(b, db);
  db->set_episode_key(11);
  db->set_first_step(3);
  ASSERT_OK_AND_ASSIGN(auto one, Submit(first, &kind));
  EXPECT_TRUE(recorder_.seen.empty()) << "nothing sampleable before the episode ends";
  EXPECT_FALSE(one.stored[0].ends);
  EXPECT_EQ(intake_.open_episodes(), 1u);
  ASSERT_OK_AND_ASSIGN(auto two, Submit(last, &kind));
  EXPECT_TRUE(two.stored[0].ends && two.stored[0].whole);
  EXPECT_EQ(two.stored[0].length, 6);
  using Seen = std::tuple<int64_t, bool, bool>;
  EXPECT_EQ(recorder_.seen, (std::vector<Seen>{{6, false, true}}));
  EXPECT_EQ(intake_.open_episodes(), 0u);
  EXPECT_EQ(intake_.global_episodes(), 1u);
  // A piece that does not continue its open episode is refused, nothing stored.
  first.set_sequence(3);
  ASSERT_THAT(Submit(first, &kind), IsOk());
  last.set_sequence(4);
  db->set_first_step(2);
  EXPECT_THAT(Submit(last, &kind), StatusIs(absl::StatusCode::kInvalidArgument));
  EXPECT_EQ(kind, "episode_piece");
  EXPECT_EQ(intake_.open_episodes(), 1u);
  EXPECT_EQ(recorder_.seen.size(), 1u);
}

TEST_F(Intake, AJournalThatCannotWriteRefusesTheRequestAndStoresNothing) {
  ASSERT_OK_AND_ASSIGN(auto journal, EpisodeJournal::Open(dir_, false, nullptr));
  intake_.AttachJournal(std::move(journal));
  std::string kind;
  ASSERT_THAT(Submit(Request(1, 1, 1), &kind), IsOk());
  absl::StatusOr<EpisodeIntake::Accepted> refused;
  {
    const FileSizeLimit full(fs::file_size(Files(dir_).back()) + 40);  // part of a record fits
    refused = Submit(Request(1, 2, 1), &kind);
  }
  EXPECT_THAT(refused, StatusIs(absl::StatusCode::kUnavailable, HasSubstr("journal")));
  EXPECT_EQ(kind, "journal");
  EXPECT_EQ(recorder_.seen.size(), 1u);
  EXPECT_EQ(intake_.global_episodes(), 1u);
  EXPECT_EQ(intake_.Position().journal_records(), 1u);
  ASSERT_OK_AND_ASSIGN(auto resent, Submit(Request(1, 2, 1), &kind));
  EXPECT_FALSE(resent.duplicate) << "a refused request is stored when it is sent again";
  EXPECT_EQ(intake_.Position().journal_records(), 2u);
}

TEST_F(Intake, PositionAndRestoreCarryTheCountsAndEverySequence) {
  ASSERT_OK_AND_ASSIGN(auto journal, EpisodeJournal::Open(dir_, false, nullptr));
  intake_.AttachJournal(std::move(journal));
  std::string kind;
  ASSERT_THAT(Submit(Request(4, 1, 2), &kind), IsOk());
  ASSERT_THAT(Submit(Request(4, 2, 1), &kind), IsOk());
  const v1::CheckpointMetadata p = intake_.Position();
  EXPECT_EQ(p.global_episodes(), 3u);
  EXPECT_EQ(p.steps_received(), 12u);
  EXPECT_TRUE(p.journal());
  EXPECT_EQ(p.journal_records(), 2u);
  ASSERT_EQ(p.accepted_size(), 1);
  EXPECT_EQ(p.accepted(0).sequence(), 2u);
  EpisodeIntake restored(&checker_, OpenEpisodesConfig{200, true}, false);
  restored.Restore(p);
  EXPECT_EQ(restored.global_episodes(), 3u);
  Recorder r;
  auto checked = restored.Check("a", Request(4, 2, 1), &kind);
  ASSERT_THAT(checked, IsOk());
  ASSERT_OK_AND_ASSIGN(auto again, restored.Accept("a", Request(4, 2, 1), *checked,
                                                   r.inserter(), &kind));
  EXPECT_TRUE(again.duplicate) << "the restored sequence still recognises a resend";
}

TEST(PolicyPublisher, RefusesNonFiniteWeightsAndConvertsEachVersionOnce) {
  PolicyPublisher publisher;
  EXPECT_EQ(publisher.Wait(0, absl::ZeroDuration()), nullptr);
  nets::NamedTensor t{"0.weight", {2}, {1.0f, 2.0f}};
  const uint64_t before = TensorConversions();
  ASSERT_THAT(publisher.Publish(3, {t}, 10, 0.5), IsOk());
  auto first = publisher.Wait(0, absl::ZeroDuration());
  ASSERT_NE(first, nullptr);
  EXPECT_EQ(first->version, 3u);
  EXPECT_EQ(first->update.global_episodes(), 10u);
  EXPECT_EQ(first->update.tensors_size(), 1);
  t.data[1] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THAT(publisher.Publish(4, {t}, 11, 0.5),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("0.weight")));
  EXPECT_EQ(publisher.version(), 3u) << "the last finite version stays";
  EXPECT_EQ(publisher.Wait(3, absl::Milliseconds(10)), first) << "no newer version: the same one";
  EXPECT_EQ(publisher.published(), 1u);
  EXPECT_EQ(TensorConversions() - before, 1u);
}

TEST(LearnerStats, CountsRefusalsScoresEvaluationOnceAndKeepsTheActorTableBounded) {
  LearnerStats stats(absl::ZeroDuration());  // every id expires at once when the table is full
  stats.CountError("episode_piece");
  stats.CountError("episode_piece");
  v1::SubmitEpisodesRequest eval = Request(2, 1, 2, 5);
  eval.set_evaluation(true);
  eval.mutable_episodes(0)->set_goal_scored(true);
  const std::vector<Episode> episodes = {PlatformEpisode(5, 0), PlatformEpisode(5, 0)};
  EXPECT_TRUE(stats.ScoreEvaluation("e", eval, episodes));
  EXPECT_FALSE(stats.ScoreEvaluation("e", eval, episodes)) << "a resend is not scored twice";
  StoredEpisode tail;  // an episode whose first pieces were not seen: counted, not scored
  tail.steps = 3;
  tail.ends = true;
  StoredEpisode whole = tail;
  whole.whole = true;
  whole.length = 4;
  whole.episode_return = 2.0;
  stats.CountStored("t", {tail, whole});
  v1::LearnerStatusResponse s;
  stats.Fill(7, &s);
  ASSERT_EQ(s.errors_size(), 1);
  EXPECT_EQ(s.errors(0).kind(), "episode_piece");
  EXPECT_EQ(s.errors(0).count(), 2u);
  EXPECT_EQ(s.eval_episodes(), 2u);
  EXPECT_DOUBLE_EQ(s.eval_p_goal(), 0.5);
  EXPECT_DOUBLE_EQ(s.recent_return(), 2.0);
  ASSERT_EQ(s.actors_size(), 2);
  EXPECT_EQ(s.actors(1).actor_id(), "t");
  EXPECT_EQ(s.actors(1).episodes(), 2u);
  EXPECT_EQ(s.actors(1).policy_lag(), 7u);
  for (size_t i = 2; i < LearnerStats::kMaxActors; ++i) {
    stats.CountStored(absl::StrCat("id", i), {tail});
  }
  EXPECT_THAT(stats.Admit("new"), IsOk()) << "the idle ids are forgotten for a new one";
  LearnerStats keeps(absl::Hours(1));
  for (size_t i = 0; i < LearnerStats::kMaxActors; ++i) {
    keeps.CountStored(absl::StrCat("id", i), {tail});
  }
  EXPECT_THAT(keeps.Admit("id0"), IsOk());
  EXPECT_THAT(keeps.Admit("new"), StatusIs(absl::StatusCode::kResourceExhausted));
}

class RecoveryTest : public Intake {
 protected:
  RecoveryConfig Config() const { return RecoveryConfig{dir_, 2, true, false}; }
};

TEST_F(RecoveryTest, WritesAndResumesThePositionAndStoresTheJournalAfterIt) {
  {
    Recovery recovery(Config());
    ASSERT_THAT(recovery.StartFresh(&intake_), IsOk());
    std::string kind;
    ASSERT_THAT(Submit(Request(9, 1, 2), &kind), IsOk());
    ASSERT_OK_AND_ASSIGN(std::string path,
                         recovery.Write(40, "weights-40", intake_.Position(), &intake_));
    EXPECT_THAT(path, HasSubstr("checkpoint-40.pt"));
    ASSERT_THAT(Submit(Request(9, 2, 3), &kind), IsOk());  // after the checkpoint
  }
  EXPECT_THAT(Recovery(Config()).StartFresh(&intake_),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("--resume")));
  EpisodeIntake fresh(&checker_, OpenEpisodesConfig{200, true}, false);
  Recorder replayed;
  std::vector<std::string> loaded;
  auto load = [&](const std::string& path) {
    loaded.push_back(path);
    return absl::OkStatus();
  };
  ASSERT_OK_AND_ASSIGN(auto resumed,
                       Recovery(Config()).Resume(load, &fresh, replayed.inserter()));
  ASSERT_EQ(loaded.size(), 1u);
  EXPECT_EQ(resumed.records, 1u);
  EXPECT_EQ(resumed.episodes, 3u);
  EXPECT_EQ(replayed.seen.size(), 3u) << "only the request after the checkpoint is stored again";
  EXPECT_EQ(fresh.global_episodes(), 5u);
  EXPECT_EQ(fresh.Position().journal_records(), 2u);
}

TEST_F(RecoveryTest, FallsBackWhenTheNewestDoesNotLoadAndSaysWhenNothingDoes) {
  Recovery recovery(Config());
  ASSERT_THAT(recovery.StartFresh(&intake_), IsOk());
  std::string kind;
  ASSERT_THAT(Submit(Request(9, 1, 1), &kind), IsOk());
  ASSERT_THAT(recovery.Write(10, "w10", intake_.Position(), &intake_), IsOk());
  ASSERT_THAT(Submit(Request(9, 2, 1), &kind), IsOk());
  ASSERT_THAT(recovery.Write(20, "w20", intake_.Position(), &intake_), IsOk());
  intake_.AttachJournal(nullptr);  // as a killed learner: the files stay
  auto refuse_20 = [](const std::string& path) {
    return path.find("checkpoint-20") != std::string::npos
               ? absl::DataLossError("damaged")
               : absl::OkStatus();
  };
  EpisodeIntake fresh(&checker_, OpenEpisodesConfig{200, true}, false);
  Recorder replayed;
  ASSERT_OK_AND_ASSIGN(auto resumed,
                       Recovery(Config()).Resume(refuse_20, &fresh, replayed.inserter()));
  EXPECT_THAT(resumed.from, HasSubstr("checkpoint-10"));
  EXPECT_EQ(resumed.records, 1u) << "the journal still holds what the older one needs";
  EXPECT_EQ(fresh.global_episodes(), 2u);
  EpisodeIntake none(&checker_, OpenEpisodesConfig{200, true}, false);
  auto refuse_all = [](const std::string&) { return absl::DataLossError("damaged"); };
  EXPECT_THAT(Recovery(Config()).Resume(refuse_all, &none, replayed.inserter()),
              StatusIs(absl::StatusCode::kDataLoss, HasSubstr("no checkpoint")));
  char empty[] = "/tmp/mpdqn-recovery-empty-XXXXXX";
  ASSERT_NE(mkdtemp(empty), nullptr);
  EXPECT_THAT(Recovery(RecoveryConfig{empty, 2, true, false})
                  .Resume(refuse_all, &none, replayed.inserter()),
              StatusIs(absl::StatusCode::kNotFound));
  fs::remove_all(empty);
}

}  // namespace
}  // namespace mpdqn::learner
