// Reading AgentConfig / ReplayConfig from config-file options (keys in deploy/configs/README).
#pragma once

#include "absl/status/statusor.h"
#include "common/options.h"
#include "learner/agents/agent.h"

namespace mpdqn::learner {

// Keys: batch_size, gamma, beta, lr_q, lr_actor, tau_q, tau_actor, clip_grad, adam_beta1,
// adam_beta2, adam_eps, weighting, indexed, zero_index_gradients, inverting_gradients.
absl::StatusOr<AgentConfig> AgentConfigFrom(OptionReader& options, nets::NetworkConfig networks);

// Keys: replay_capacity, reward_scale, compat_truncation_as_terminal,
// compat_store_all_nonterminal, compat_first_return_zero (gamma comes from the agent).
absl::StatusOr<ReplayConfig> ReplayConfigFrom(OptionReader& options, const AgentConfig& agent);

}  // namespace mpdqn::learner
