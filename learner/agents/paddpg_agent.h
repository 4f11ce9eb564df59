// PaddpgAgent: PA-DDPG (Hausknecht & Stone) as in algorithms.md §7 — critic on (s, α, x),
// actor ascending the critic through inverted gradients, soft updates actor then critic.
#pragma once

#include "learner/agents/agent.h"

namespace mpdqn::learner {

class PaddpgAgent final : public Agent {
 public:
  PaddpgAgent(const AgentConfig& config, torch::Device device, uint64_t seed);
  UpdateStats Update(const Batch& batch, UpdateTrace* trace = nullptr) override;

 private:
  torch::Tensor low_, high_;  // [K + P]: α and x bounds, all (−1, 1)
};

}  // namespace mpdqn::learner
