// Greedy evaluation, the paper's protocol: ε = 0, no parameter noise, a fixed number of whole
// episodes, spread evenly over the environments (environment i contributes its first m_i
// episodes, Σ m_i = N) so short episodes are not over-counted.
#pragma once

#include "absl/status/statusor.h"
#include "actor/environment.h"
#include "common/nets/policy.h"

namespace mpdqn::actor {

struct EvaluationResult {
  int episodes = 0;
  double mean_return = 0.0;
  double std_return = 0.0;
  double p_goal = 0.0;                // fraction of episodes ending in a goal
  double mean_steps_to_goal = 0.0;    // actions per goal-scoring episode (0 if none)
  // The MP-DQN scripts' "Ave. timesteps per goal": steps of goal episodes / all episodes
  // (= p_goal × mean_steps_to_goal; hfo.md §6.2).
  double steps_to_goal_per_episode = 0.0;
  double mean_length = 0.0;
  double seconds = 0.0;
};

absl::StatusOr<EvaluationResult> EvaluateGreedy(nets::PolicyNetworks policy,
                                                BatchedEnvironment* env, int episodes);

}  // namespace mpdqn::actor
