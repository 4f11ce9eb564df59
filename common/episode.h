// Episode: one whole episode as an actor assembles it and the learner's replay memory takes
// it (whole, because the mixed n-step target needs each step's Monte-Carlo return).
#pragma once

#include <cstdint>
#include <string>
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
  // Validate() without the values: at least one transition, element counts match the sizes.
  absl::Status CheckCounts() const;
};

// What a receiver accepts, from its own domain and algorithm (never from the episode).
struct EpisodeLimits {
  int32_t observation_size = 0;
  int32_t parameter_size = 0;
  int32_t score_size = 0;
  int32_t num_actions = 0;    // every action index in [0, num_actions); 0 = not checked
  int32_t max_length = 0;     // most transitions (the domain's max_episode_steps); 0 = no limit
};

// Largest magnitude accepted for any observation, parameter, score or reward. The domains'
// values are O(1)–O(100); a finite 1e30 would overflow the loss to inf and poison the weights.
inline constexpr double kMaxEpisodeValueMagnitude = 1e6;

// Everything Validate() checks, then the sizes, action indices, length and value magnitudes
// against `limits`. The error names the field and index ("actions[3] = 7 outside [0, 3)");
// `kind`, when given, receives the refusal's kind for counting: episode_shape,
// episode_length, episode_malformed, episode_action, episode_value.
absl::Status ValidateEpisode(const Episode& episode, const EpisodeLimits& limits,
                             std::string* kind = nullptr);

// The same checks for transition t of an episode that may still be in progress (shape, t
// within the arrays and the length limit, its action, the values of s_t, s_t+1, x_t, α_t, r_t).
absl::Status ValidateTransition(const Episode& episode, int64_t t, const EpisodeLimits& limits);

}  // namespace mpdqn
