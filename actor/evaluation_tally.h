// The paper's evaluation figures of a set of finished episodes (hfo.md §6.2). Torch-free.
#pragma once

#include "actor/episode_summary.h"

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

}  // namespace mpdqn::actor
