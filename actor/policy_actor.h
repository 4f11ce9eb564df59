// PolicyActor: acts for N environments with one batched forward pass of the policy networks
// and per-environment exploration, and assembles the transitions into whole Episodes. The
// same object drives in-process training (mpdqn-train, sharing the learner's online networks)
// and actor processes (with their own copy, refreshed by weight pushes).
#pragma once

#include <vector>

#include "absl/status/status.h"
#include "actor/episode_summary.h"
#include "actor/exploration.h"
#include "common/episode.h"
#include "common/nets/policy.h"
#include "mpdqn/v1/env_service.pb.h"

namespace mpdqn::actor {


// An episode that ended in a vector step, with everything known about it in one record.
struct FinishedEpisode {
  int env = 0;  // the environment it ran in
  Episode episode;
  EpisodeSummary summary;
  bool counted = true;  // within the collector's quota (see actor/collector.h)
  uint64_t policy_version = 0;  // of the weights it ended with (the collector's, when set)
};

class PolicyActor {
 public:
  // `policy` is used, not copied (thread-compatibility is the caller's business). The policy's
  // sizes must match the session's spec: CheckCompatible tells (both come from other processes).
  static absl::Status CheckCompatible(const nets::PolicyNetworks& policy,
                                      const v1::OpenSessionResponse& opened);
  PolicyActor(nets::PolicyNetworks policy, const v1::OpenSessionResponse& opened,
              const ExplorationConfig& exploration, uint64_t seed);

  // Observations after a (re)open: num_envs × observation_size.
  void Begin(const std::vector<float>& observations);
  // Fills `request` with one action per environment for the current observations: greedy
  // when epsilon < 0 (no exploration at all), else ε-greedy with parameter noise.
  void Act(double epsilon, v1::StepRequest* request);
  // Consumes the step's results: appends every transition and appends each episode that ended
  // to `finished`, in environment order. A response whose shape does not match the session (it
  // comes from another process) is refused with InvalidArgument before anything is appended.
  absl::Status Observe(const v1::StepResponse& response, std::vector<FinishedEpisode>* finished);

  int num_envs() const { return num_envs_; }
  // Environment `env`'s episode in progress: after Observe, its newest transition is the last
  // one (for an environment whose episode just ended, see `finished` instead).
  const Episode& episode_in_progress(int env) const { return building_[env]; }
  nets::PolicyNetworks& policy() { return policy_; }

 private:
  void StartEpisode(int env, const float* observation);
  absl::Status CheckResponse(const v1::StepResponse& response) const;

  nets::PolicyNetworks policy_;
  const int num_envs_, obs_size_, param_size_, num_actions_;
  const bool paddpg_;
  Explorer explorer_;
  std::vector<float> observations_;
  std::vector<Episode> building_;
  // Last chosen actions (per env), needed when the step's results come back.
  std::vector<int> actions_;
  std::vector<float> params_, scores_;
};

}  // namespace mpdqn::actor
