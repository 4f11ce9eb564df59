// Exploration as the reference does it (algorithms.md §2, §7): ε-greedy over the discrete
// action with ε annealed linearly on the global episode count, plus Ornstein–Uhlenbeck or
// uniform noise on the parameters. Pure C++ (no torch): it edits actions chosen by a policy.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "common/options.h"

namespace mpdqn::actor {

// ε(e) = initial − (initial − final)·e/episodes while e < episodes, then final.
struct EpsilonSchedule {
  double initial = 1.0;
  double final = 0.01;
  int64_t episodes = 1000;
  double Value(int64_t episode) const;
};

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
