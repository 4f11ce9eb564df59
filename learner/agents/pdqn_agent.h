// PdqnAgent: P-DQN, MP-DQN and SP-DQN — one agent, the Q head (single-pass, multi-pass,
// split) chosen by the algorithm in its NetworkConfig (algorithms.md §5, §8).
#pragma once

#include "learner/agents/agent.h"

namespace mpdqn::learner {

class PdqnAgent final : public Agent {
 public:
  PdqnAgent(const AgentConfig& config, torch::Device device, uint64_t seed);
  UpdateStats Update(const Batch& batch, UpdateTrace* trace = nullptr) override;

 private:
  UpdateStats UpdateAutograd(const Batch& batch, UpdateTrace* trace);
  UpdateStats UpdateDense(const Batch& batch, UpdateTrace* trace);

  // K weights of the parameter-actor objective (undefined tensor = no weighting).
  torch::Tensor LossWeights(const torch::Tensor& actions, UpdateTrace* trace);

  torch::Tensor param_low_, param_high_;  // [P] scaled bounds (−1, 1)
  torch::Tensor block_of_param_;          // [P] int64: the action owning each parameter

  // Dense path: tapes and buffers reused across updates (no allocation once sized).
  struct DenseScratch {
    nets::dense::QTape q_tape;
    nets::dense::MlpTape actor_tape;
    std::vector<float> next_x, next_q, target, q_values, dq, x, q_hat, delta, dout;
  };
  DenseScratch dense_;
};

}  // namespace mpdqn::learner
