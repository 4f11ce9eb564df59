// Collector: the one episode loop's step — step a batched environment with the actions chosen,
// observe the results through the PolicyActor, and mark which finished episodes count under an
// EpisodeQuota. mpdqn-train (the Trainer), greedy evaluation and mpdqn-actor (RunActor) all
// step through it; choosing the actions (PolicyActor::Act, with their ε) and what to do with
// the episodes stay with the caller, because the three differ there (the trainer chooses the
// next actions before its updates, as the reference does).
#pragma once

#include <cstdint>
#include <vector>

#include "absl/status/status.h"
#include "actor/environment.h"
#include "actor/policy_actor.h"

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

class Collector {
 public:
  // Both are used, not owned.
  Collector(PolicyActor* actor, BatchedEnvironment* env) : actor_(actor), env_(env) {}

  // One vector step with `request` (from actor->Act): steps the environments, observes the
  // results, and appends the episodes that ended to `finished` (cleared first) with `counted`
  // set from `quota`. A failed step or a malformed response is returned as is.
  absl::Status Step(const v1::StepRequest& request, EpisodeQuota* quota,
                    std::vector<FinishedEpisode>* finished);
  int64_t steps() const { return steps_; }  // environment steps so far
  // The policy version the next steps act with; stamped on every episode that ends.
  void set_policy_version(uint64_t version) { policy_version_ = version; }

 private:
  PolicyActor* actor_;
  BatchedEnvironment* env_;
  v1::StepResponse response_;
  int64_t steps_ = 0;
  uint64_t policy_version_ = 0;
};

}  // namespace mpdqn::actor
