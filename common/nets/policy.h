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
#include "common/nets/q_network.h"

namespace mpdqn::nets {

enum class Algorithm { kPdqn, kMpdqn, kSpdqn, kPaddpg };
absl::StatusOr<Algorithm> ParseAlgorithm(const std::string& name);  // pdqn mpdqn spdqn paddpg
const char* AlgorithmName(Algorithm a);
absl::StatusOr<Activation> ParseActivation(const std::string& name);  // relu leaky_relu
const char* ActivationName(Activation a);
inline bool IsPdqnFamily(Algorithm a) { return a != Algorithm::kPaddpg; }
QHead HeadOf(Algorithm a);  // P-DQN family only

// Bounds NetworkConfig::Validate enforces (a config may come from another process).
inline constexpr int64_t kMaxStateSize = 4096;
inline constexpr size_t kMaxActions = 256;
inline constexpr int64_t kMaxParameterBlock = 256;
inline constexpr size_t kMaxHiddenLayers = 8;
inline constexpr int64_t kMaxHiddenWidth = 8192;

struct NetworkConfig {
  Algorithm algorithm = Algorithm::kMpdqn;
  int64_t state_size = 0;
  std::vector<int64_t> param_sizes;  // P_k per discrete action
  // P-DQN family: Q-network and parameter actor. PA-DDPG: critic and actor.
  std::vector<int64_t> q_hidden, actor_hidden;
  Activation q_activation = Activation::kReLU, actor_activation = Activation::kReLU;
  double q_output_std = -1.0;     // see MlpConfig::output_init_std
  double actor_output_std = 1e-4;
  // Fixed passthrough layer s → x: [P × S] weights and [P] bias (empty = zeros).
  std::vector<float> passthrough_weight, passthrough_bias;

  int64_t num_actions() const { return static_cast<int64_t>(param_sizes.size()); }
  int64_t param_size() const;
  absl::Status Validate() const;
};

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

// Named float32 tensors, the unit of weight transfer and checkpoints.
struct NamedTensor {
  std::string name;
  std::vector<int64_t> shape;
  std::vector<float> data;
};
// Every parameter of `modules` (registration order), copied to host memory.
std::vector<NamedTensor> ExportParameters(const std::vector<torch::nn::Module*>& modules);
// Copies `tensors` into the parameters of `modules`; InvalidArgument on any name, count or
// shape mismatch (nothing is changed then).
absl::Status ImportParameters(const std::vector<NamedTensor>& tensors,
                              const std::vector<torch::nn::Module*>& modules);

}  // namespace mpdqn::nets
