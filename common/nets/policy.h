// The networks of one algorithm and the greedy policy they define: the code actors and the
// learner share. P-DQN family (P-DQN, MP-DQN, SP-DQN): a parameter actor x(s) and a Q-network
// with the algorithm's head, a = argmax_k Q(s, x(s))_k. PA-DDPG: an actor (α(s), x(s)) and a
// critic, a = argmax_k α_k. Acting is one batched forward pass for many states.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "common/nets/ddpg_nets.h"
#include "common/nets/network_config.h"
#include "common/nets/q_network.h"

namespace mpdqn::nets {

struct GreedyActions {
  torch::Tensor actions;  // [B] int64
  torch::Tensor params;   // [B, P] all parameters
  torch::Tensor values;   // [B, K]: Q(s, x(s)) (P-DQN family) or α(s) (PA-DDPG)
};

// All online networks of an algorithm. Acting needs only the parameter actor + Q-network
// (P-DQN family) or the actor (PA-DDPG); the critic is carried for the learner.
class PolicyNetworksImpl : public torch::nn::Module {
 public:
  explicit PolicyNetworksImpl(const NetworkConfig& config);

  // Greedy actions for states [B, S] (no gradient; first index on ties).
  GreedyActions Act(const torch::Tensor& states);

  const NetworkConfig& config() const { return config_; }
  // P-DQN family.
  ParamActor& param_actor() { return param_actor_; }
  QNetwork& q() { return *q_; }
  // PA-DDPG.
  DdpgActor& ddpg_actor() { return ddpg_actor_; }
  DdpgCritic& critic() { return critic_; }

  // The modules whose parameters acting needs, in a fixed order (the weights actors receive).
  std::vector<torch::nn::Module*> ActingModules();

 private:
  NetworkConfig config_;
  ParamActor param_actor_{nullptr};
  std::shared_ptr<QNetwork> q_;
  DdpgActor ddpg_actor_{nullptr};
  DdpgCritic critic_{nullptr};
};
TORCH_MODULE(PolicyNetworks);

// Every parameter of `modules` (registration order), copied to host memory.
std::vector<NamedTensor> ExportParameters(const std::vector<torch::nn::Module*>& modules);
// Copies `tensors` into the parameters of `modules`; InvalidArgument on any name, count or
// shape mismatch (nothing is changed then).
absl::Status ImportParameters(const std::vector<NamedTensor>& tensors,
                              const std::vector<torch::nn::Module*>& modules);

}  // namespace mpdqn::nets
