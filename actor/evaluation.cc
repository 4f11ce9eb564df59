#include "actor/evaluation.h"

#include <cmath>

#include "absl/time/clock.h"
#include "actor/policy_actor.h"
#include "common/status.h"

namespace mpdqn::actor {

absl::StatusOr<EvaluationResult> EvaluateGreedy(nets::PolicyNetworks policy,
                                                BatchedEnvironment* env, int episodes) {
  if (episodes < 1) return absl::InvalidArgumentError("evaluation needs at least one episode");
  const absl::Time start = absl::Now();
  PolicyActor actor(policy, env->opened(), ExplorationConfig(), /*seed=*/0);
  const int n = actor.num_envs();
  std::vector<int> quota(n, episodes / n);
  for (int i = 0; i < episodes % n; ++i) ++quota[i];
  int remaining = episodes;
  double sum = 0, sum_sq = 0, length_sum = 0, goal_steps = 0;
  int goals = 0;
  v1::StepRequest request;
  v1::StepResponse response;
  std::vector<std::pair<int, EpisodeSummary>> summaries;
  while (remaining > 0) {
    actor.Act(/*epsilon=*/-1.0, &request);
    RETURN_IF_ERROR(env->Step(request, &response));
    summaries.clear();
    actor.Observe(response, nullptr, &summaries);
    for (const auto& [i, s] : summaries) {
      if (quota[i] == 0) continue;
      --quota[i];
      --remaining;
      sum += s.episode_return;
      sum_sq += s.episode_return * s.episode_return;
      length_sum += s.length;
      if (s.goal) {
        ++goals;
        goal_steps += s.length;
      }
    }
  }
  EvaluationResult r;
  r.episodes = episodes;
  r.mean_return = sum / episodes;
  r.std_return = std::sqrt(std::max(0.0, sum_sq / episodes - r.mean_return * r.mean_return));
  r.p_goal = static_cast<double>(goals) / episodes;
  r.mean_steps_to_goal = goals ? goal_steps / goals : 0.0;
  r.steps_to_goal_per_episode = goal_steps / episodes;
  r.mean_length = length_sum / episodes;
  r.seconds = absl::ToDoubleSeconds(absl::Now() - start);
  return r;
}

}  // namespace mpdqn::actor
