// Exploration settings shared by the learner (which publishes ε on the global episode count)
// and the actors (which apply it): the ε schedule and the exploration config with its preset
// keys (algorithms.md §2, §7). Pure C++; the per-environment noise state is actor/exploration.h.
#pragma once

#include <cstdint>

#include "absl/status/statusor.h"
#include "common/options.h"

namespace mpdqn {

// ε(e) = initial − (initial − final)·e/episodes while e < episodes, then final.
struct EpsilonSchedule {
  double initial = 1.0;
  double final = 0.01;
  int64_t episodes = 1000;
  double Value(int64_t episode) const;
};

// How parameters are explored (the paper: OU for Platform and Goal, uniform for HFO).
enum class ParamNoise {
  // The actor's parameters plus Ornstein–Uhlenbeck noise on the chosen action's block, for
  // greedy and random discrete actions alike (a random action keeps the actor's parameters).
  kOrnsteinUhlenbeck,
  // A random discrete action gets parameters uniform in [−1, 1]; greedy ones the actor's.
  kUniform,
  // Always the actor's parameters.
  kNone,
};

struct ExplorationConfig {
  EpsilonSchedule epsilon;
  ParamNoise param_noise = ParamNoise::kOrnsteinUhlenbeck;
  double ou_theta = 0.15, ou_sigma = 1e-4, ou_mu = 0.0;
  // Reference quirk, off by default: the OU process is never reset (one process over all of
  // training instead of one per episode).
  bool ou_never_reset = false;
  absl::Status Validate() const;
};

// Reads the exploration keys (epsilon_initial, epsilon_final, epsilon_episodes, param_noise
// = ou | uniform | none, ou_theta, ou_sigma, ou_mu, compat_ou_never_reset).
absl::StatusOr<ExplorationConfig> ExplorationConfigFrom(OptionReader& options);

}  // namespace mpdqn
