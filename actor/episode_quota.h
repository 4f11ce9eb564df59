// EpisodeQuota: which finished episodes count — a training budget or a fixed-size evaluation.
// Torch-free (the Q-PAMDP trainer counts with it too).
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

namespace mpdqn::actor {

// Which finished episodes count.
class EpisodeQuota {
 public:
  // Every episode.
  static EpisodeQuota Unlimited() { return EpisodeQuota(-1, {}); }
  // The first `n` episodes to end, in the order they end (ties in environment order).
  static EpisodeQuota Total(int64_t n) { return EpisodeQuota(n, {}); }
  // Environment i's first ⌊n/E⌋ episodes, one more for i < n mod E: a fixed-size evaluation
  // that does not over-count short episodes (which end, and so would be taken, first).
  static EpisodeQuota PerEnvironment(int num_envs, int64_t n);

  // Counts an episode of environment `env` if the quota allows; false if it does not.
  bool Take(int env);
  // True once no further episode can count.
  bool done() const { return left_ == 0; }
  int64_t taken() const { return taken_; }

 private:
  EpisodeQuota(int64_t total, std::vector<int64_t> per_env)
      : left_(total), per_env_(std::move(per_env)) {}
  int64_t left_;  // -1 = unlimited
  std::vector<int64_t> per_env_;  // empty = no per-environment limits
  int64_t taken_ = 0;
};

}  // namespace mpdqn::actor
