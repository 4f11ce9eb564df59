// ReplayMemory: a fixed-capacity ring buffer of transitions (s, a, x, α, r, s', d, G) in
// contiguous float storage, filled a whole episode at a time (the Monte-Carlo return G of
// every step is computed on insertion), sampled uniformly with replacement straight into
// preallocated batch tensors.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include <torch/types.h>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "common/episode.h"

namespace mpdqn::learner {

struct ReplayConfig {
  int64_t capacity = 10000;
  int32_t observation_size = 0;
  int32_t parameter_size = 0;
  int32_t score_size = 0;     // K for PA-DDPG, else 0
  int32_t num_actions = 0;    // K: stored action indices lie in [0, K)
  int32_t max_episode_length = 0;  // the domain's max_episode_steps (0 = not checked)
  double gamma = 0.99;        // for the Monte-Carlo returns
  double reward_scale = 1.0;  // applied to rewards before storing (Goal: 1/50)
  // Reference quirks, off by default (algorithms.md §11):
  bool truncation_as_terminal = false;  // store time-limit ends as terminal (no bootstrap)
  bool store_all_nonterminal = false;   // PA-DDPG: every transition stored with d = 0
  bool first_return_zero = false;       // n-step driver: G_0 = 0 for episodes of ≥ 2 steps
  absl::Status Validate() const;
  // What InsertEpisode accepts (the learner checks submitted episodes against the same).
  EpisodeLimits limits() const;
};

// A minibatch (B rows) on the CPU; Batch::To moves it.
struct Batch {
  torch::Tensor states;       // [B, S]
  torch::Tensor actions;      // [B] int64
  torch::Tensor params;       // [B, P]
  torch::Tensor scores;       // [B, K] (PA-DDPG) or undefined
  torch::Tensor rewards;      // [B] (scaled)
  torch::Tensor next_states;  // [B, S]
  torch::Tensor terminals;    // [B] 1.0 / 0.0 as stored
  torch::Tensor returns;      // [B] Monte-Carlo returns (scaled rewards)
  int64_t size() const { return states.defined() ? states.size(0) : 0; }
  Batch To(const torch::Device& device) const;
};

class EpisodeChecker;

// An episode an EpisodeChecker accepted (only it makes one): the replay that owns the checker
// inserts it without checking again. Refers to the episode, which must outlive it.
class CheckedEpisode {
 public:
  const Episode& episode() const { return *episode_; }

 private:
  friend class EpisodeChecker;
  friend class ReplayMemory;
  CheckedEpisode(const Episode* episode, const EpisodeChecker* checker)
      : episode_(episode), checker_(checker) {}
  const Episode* episode_;
  const EpisodeChecker* checker_;
};

// The one check every stored episode passes: ValidateEpisode against a replay's limits.
// Immutable, so any thread may use it without the replay's lock.
class EpisodeChecker {
 public:
  explicit EpisodeChecker(const EpisodeLimits& limits) : limits_(limits) {}
  // InvalidArgument naming the field; `kind` gets the refusal's kind.
  absl::StatusOr<CheckedEpisode> Check(const Episode& episode, std::string* kind = nullptr) const;
  const EpisodeLimits& limits() const { return limits_; }

 private:
  const EpisodeLimits limits_;
};

class ReplayMemory {
 public:
  explicit ReplayMemory(const ReplayConfig& config);

  // This replay's checker (its limits()).
  const EpisodeChecker& checker() const { return checker_; }
  // Appends the transitions of an episode this replay's checker accepted, overwriting the
  // oldest when full.
  void Insert(const CheckedEpisode& episode);
  // checker().Check, then Insert (nothing stored if the check fails).
  absl::Status InsertEpisode(const Episode& episode);

  // Appends transition t of `episode` (which may still be in progress) as it happens: the
  // reference's per-step loop. `ended`: t is the episode's last transition and the episode is
  // over (its `terminal` flag then applies). The Monte-Carlo return is not known yet and is
  // stored as 0, so this is only for one-step targets (β = 0). Transition t is checked against
  // limits() (ValidateTransition), nothing stored if it fails.
  absl::Status InsertTransition(const Episode& episode, int64_t t, bool ended);
  // Appends every transition of a checked piece of an episode (SubmitEpisodes pieces) as it
  // arrives, with Monte-Carlo returns of 0 (one-step targets only, as InsertTransition).
  // `ended`: the piece is the episode's last (its `terminal` flag then applies to its last
  // transition).
  void InsertSteps(const CheckedEpisode& piece, bool ended);

  int64_t size() const { return size_; }
  int64_t capacity() const { return config_.capacity; }
  int64_t inserted_total() const { return inserted_; }
  int64_t bytes() const;
  const ReplayConfig& config() const { return config_; }

  // B indices uniform on [0, size) with replacement, gathered into `out` (tensors reused when
  // their shape already fits). size() must be > 0.
  void Sample(int64_t batch_size, std::mt19937_64& rng, Batch* out) const;
  // Gathers the given ring indices (tests, parity).
  void Gather(const std::vector<int64_t>& indices, Batch* out) const;

  // Direct access to a stored transition's return (tests).
  float stored_return(int64_t i) const { return returns_[i]; }
  float stored_terminal(int64_t i) const { return terminals_[i]; }

 private:
  void EnsureBatch(int64_t b, Batch* out) const;
  // Writes one transition into the next slot.
  void Store(const Episode& e, int64_t t, bool terminal, double mc_return);

  ReplayConfig config_;
  EpisodeChecker checker_;
  int64_t size_ = 0, next_ = 0, inserted_ = 0;
  std::vector<float> states_, next_states_, params_, scores_, rewards_, terminals_, returns_;
  std::vector<int64_t> actions_;
  mutable std::vector<int64_t> index_scratch_;
};

}  // namespace mpdqn::learner
