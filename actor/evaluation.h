// Greedy evaluation, the paper's protocol: ε = 0, no parameter noise, a fixed number of whole
// episodes, spread evenly over the environments (environment i contributes its first m_i
// episodes, Σ m_i = N) so short episodes are not over-counted.
#pragma once

#include "absl/status/statusor.h"
#include "actor/environment.h"
#include "actor/policy_actor.h"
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

// The evaluation figures of a set of finished episodes (the paper's metrics, hfo.md §6.2).
class EvaluationTally {
 public:
  void Add(const EpisodeSummary& s);
  int episodes() const { return episodes_; }
  EvaluationResult Result() const;  // `seconds` left 0

 private:
  int episodes_ = 0, goals_ = 0;
  double sum_ = 0, sum_sq_ = 0, length_sum_ = 0, goal_steps_ = 0;
};

absl::StatusOr<EvaluationResult> EvaluateGreedy(nets::PolicyNetworks policy,
                                                BatchedEnvironment* env, int episodes);

}  // namespace mpdqn::actor
