#include "actor/evaluation_tally.h"

#include <algorithm>
#include <cmath>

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

}  // namespace mpdqn::actor
