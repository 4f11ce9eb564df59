// What a single-process training loop reports (the Trainer and the Q-PAMDP trainer alike),
// torch-free.
#pragma once

#include <cstdint>

namespace mpdqn::learner {

// One finished training episode, in the order episodes are counted.
struct EpisodeRecord {
  int64_t index = 0;  // 1-based
  double episode_return = 0.0;
  int length = 0;
  bool goal = false;
  double epsilon = 0.0;  // ε it was played with (at its last action)
};

struct TrainProgress {
  int64_t episodes = 0, steps = 0, updates = 0;
  double recent_return = 0.0, recent_p_goal = 0.0;  // over the last 100 episodes
  double epsilon = 0.0, q_loss = 0.0, elapsed_s = 0.0;
  double eval_s = 0.0;  // of elapsed_s, the time spent in periodic evaluations
  // With a target_eval_return: set when a periodic evaluation reached it (training stops there).
  bool target_reached = false;
  double target_elapsed_s = 0.0;  // wall time to it, evaluations included
};

}  // namespace mpdqn::learner
