#include "actor/evaluation.h"

#include <cmath>

#include "absl/time/clock.h"
#include "actor/collector.h"
#include "common/status.h"

namespace mpdqn::actor {

void EvaluationTally::Add(const EpisodeSummary& s) {
  ++episodes_;
  sum_ += s.episode_return;
  sum_sq_ += s.episode_return * s.episode_return;
  length_sum_ += s.length;
  if (s.goal) {
    ++goals_;
    goal_steps_ += s.length;
  }
}

EvaluationResult EvaluationTally::Result() const {
  EvaluationResult r;
  r.episodes = episodes_;
  if (episodes_ == 0) return r;
  r.mean_return = sum_ / episodes_;
  r.std_return = std::sqrt(std::max(0.0, sum_sq_ / episodes_ - r.mean_return * r.mean_return));
  r.p_goal = static_cast<double>(goals_) / episodes_;
  r.mean_steps_to_goal = goals_ ? goal_steps_ / goals_ : 0.0;
  r.steps_to_goal_per_episode = goal_steps_ / episodes_;
  r.mean_length = length_sum_ / episodes_;
  return r;
}

absl::StatusOr<EvaluationResult> EvaluateGreedy(nets::PolicyNetworks policy,
                                                BatchedEnvironment* env, int episodes) {
  if (episodes < 1) return absl::InvalidArgumentError("evaluation needs at least one episode");
  const absl::Time start = absl::Now();
  PolicyActor actor(policy, env->opened(), ExplorationConfig(), /*seed=*/0);
  Collector collector(&actor, env);
  EpisodeQuota quota = EpisodeQuota::PerEnvironment(actor.num_envs(), episodes);
  EvaluationTally tally;
  v1::StepRequest request;
  std::vector<FinishedEpisode> finished;
  while (!quota.done()) {
    actor.Act(/*epsilon=*/-1.0, &request);
    RETURN_IF_ERROR(collector.Step(request, &quota, &finished));
    for (const FinishedEpisode& f : finished) {
      if (f.counted) tally.Add(f.summary);
    }
  }
  EvaluationResult r = tally.Result();
  r.seconds = absl::ToDoubleSeconds(absl::Now() - start);
  return r;
}

}  // namespace mpdqn::actor
