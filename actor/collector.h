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
#include "actor/episode_quota.h"
#include "actor/policy_actor.h"

namespace mpdqn::actor {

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
