// Exploration as the reference does it (algorithms.md §2, §7): ε-greedy over the discrete
// action with ε annealed linearly on the global episode count, plus Ornstein–Uhlenbeck or
// uniform noise on the parameters. Pure C++ (no torch): it edits actions chosen by a policy.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "common/exploration_config.h"

namespace mpdqn::actor {

// The schedule and config live in common/ (the learner publishes ε too).
using ::mpdqn::EpsilonSchedule;
using ::mpdqn::ExplorationConfig;
using ::mpdqn::ExplorationConfigFrom;
using ::mpdqn::ParamNoise;

// X ← X + θ(μ − X) + σ·ξ, ξ ~ N(0, I); Sample returns the new X.
class OrnsteinUhlenbeck {
 public:
  OrnsteinUhlenbeck(int dims, double theta, double sigma, double mu)
      : x_(dims, mu), theta_(theta), sigma_(sigma), mu_(mu) {}
  const std::vector<double>& Sample(std::mt19937_64& rng);
  void Reset() { std::fill(x_.begin(), x_.end(), mu_); }

 private:
  std::vector<double> x_;
  double theta_, sigma_, mu_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

// Per-environment exploration state for N environments.
class Explorer {
 public:
  // `param_offsets`: o_0..o_K of the flat parameter vector; `paddpg`: explore the action
  // scores α (U[0,1)^K on a random action) instead of the index.
  Explorer(const ExplorationConfig& config, int num_envs, std::vector<int> param_offsets,
           bool paddpg, uint64_t seed);

  // Edits env i's greedy choice in place: action (and scores), params (all P of env i).
  void Explore(int env, double epsilon, int* action, float* params, float* scores);
  // Called when env i's episode ends.
  void EpisodeEnded(int env);

 private:
  ExplorationConfig config_;
  std::vector<int> offsets_;
  bool paddpg_;
  std::mt19937_64 rng_;
  std::vector<OrnsteinUhlenbeck> ou_;
};

}  // namespace mpdqn::actor
