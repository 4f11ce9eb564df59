#include "actor/evaluation.h"

#include <cmath>

#include "absl/time/clock.h"
#include "actor/collector.h"
#include "common/status.h"

namespace mpdqn::actor {

absl::StatusOr<EvaluationResult> EvaluateGreedy(nets::PolicyNetworks policy,
                                                BatchedEnvironment* env, int episodes) {
  if (episodes < 1) return absl::InvalidArgumentError("evaluation needs at least one episode");
  const absl::Time start = absl::Now();
  PolicyActor actor(std::move(policy), env->opened(), ExplorationConfig(), /*seed=*/0);
  Collector collector(&actor, env);
  EpisodeQuota quota = EpisodeQuota::PerEnvironment(actor.num_envs(), episodes);
  struct Greedy : StepObserver {
    double BeforeAct() override { return -1.0; }
    bool AfterStep(const std::vector<FinishedEpisode>& finished) override {
      for (const FinishedEpisode& f : finished) {
        if (f.counted) tally.Add(f.summary);
      }
      return true;
    }
    EvaluationTally tally;
  } greedy;
  MPDQN_RETURN_IF_ERROR(collector.Run(&quota, &greedy));
  EvaluationResult r = greedy.tally.Result();
  r.seconds = absl::ToDoubleSeconds(absl::Now() - start);
  return r;
}

}  // namespace mpdqn::actor
