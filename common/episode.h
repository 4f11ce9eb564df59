// Episode: one whole episode as an actor assembles it and the learner's replay memory takes
// it (whole, because the mixed n-step target needs each step's Monte-Carlo return).
#pragma once

#include <cstdint>
#include <vector>

#include "absl/status/status.h"

namespace mpdqn {

struct Episode {
  int32_t observation_size = 0;
  int32_t parameter_size = 0;  // P: all parameters of every action
  int32_t score_size = 0;      // K for PA-DDPG (action scores α), 0 otherwise
  // s_0 … s_T: (T + 1) × observation_size; s_T is the final observation.
  std::vector<float> observations;
  std::vector<int32_t> actions;  // T discrete actions
  std::vector<float> params;     // T × parameter_size, as the agent emitted them
  std::vector<float> scores;     // T × score_size
  std::vector<double> rewards;   // T, the domain's rewards (no scaling)
  // The last transition ended the episode by the domain's rules (no bootstrap); false when a
  // time limit cut it (truncated).
  bool terminal = false;

  int32_t length() const { return static_cast<int32_t>(actions.size()); }
  double undiscounted_return() const;
  // Sizes consistent, every value finite, at least one transition.
  absl::Status Validate() const;
};

}  // namespace mpdqn
