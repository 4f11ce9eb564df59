#include "learner/agents/agent_options.h"

#include "common/status.h"

namespace mpdqn::learner {

absl::StatusOr<AgentConfig> AgentConfigFrom(OptionReader& r, nets::NetworkConfig networks) {
  AgentConfig c;
  c.networks = std::move(networks);
  MPDQN_ASSIGN_OR_RETURN(int batch, r.Int("batch_size", 128, 1, 1 << 20));
  c.batch_size = batch;
  MPDQN_ASSIGN_OR_RETURN(c.gamma, r.Double("gamma", c.gamma, 0, 1));
  MPDQN_ASSIGN_OR_RETURN(c.beta, r.Double("beta", c.beta, 0, 1));
  MPDQN_ASSIGN_OR_RETURN(c.lr_q, r.Double("lr_q", c.lr_q, 0, 1));
  MPDQN_ASSIGN_OR_RETURN(c.lr_actor, r.Double("lr_actor", c.lr_actor, 0, 1));
  MPDQN_ASSIGN_OR_RETURN(c.tau_q, r.Double("tau_q", c.tau_q, 0, 1));
  MPDQN_ASSIGN_OR_RETURN(c.tau_actor, r.Double("tau_actor", c.tau_actor, 0, 1));
  MPDQN_ASSIGN_OR_RETURN(c.clip_grad, r.Double("clip_grad", c.clip_grad, 0, 1e9));
  MPDQN_ASSIGN_OR_RETURN(c.adam_beta1, r.Double("adam_beta1", c.adam_beta1, 0, 1));
  MPDQN_ASSIGN_OR_RETURN(c.adam_beta2, r.Double("adam_beta2", c.adam_beta2, 0, 1));
  MPDQN_ASSIGN_OR_RETURN(c.adam_eps, r.Double("adam_eps", c.adam_eps, 0, 1));
  MPDQN_ASSIGN_OR_RETURN(std::string weighting, r.String("weighting", "none"));
  MPDQN_ASSIGN_OR_RETURN(c.weighting, ParseWeighting(weighting));
  MPDQN_ASSIGN_OR_RETURN(c.indexed, r.Bool("indexed", false));
  MPDQN_ASSIGN_OR_RETURN(c.zero_index_gradients, r.Bool("zero_index_gradients", false));
  MPDQN_ASSIGN_OR_RETURN(c.inverting_gradients, r.Bool("inverting_gradients", true));
  MPDQN_ASSIGN_OR_RETURN(c.dense_kernels, r.Bool("dense_kernels", true));
  MPDQN_ASSIGN_OR_RETURN(c.reference_init, r.Bool("reference_init", true));
  MPDQN_RETURN_IF_ERROR(c.Validate());
  return c;
}

absl::StatusOr<ReplayConfig> ReplayConfigFrom(OptionReader& r, const AgentConfig& agent) {
  ReplayConfig c;
  MPDQN_ASSIGN_OR_RETURN(int capacity, r.Int("replay_capacity", 10000, 1, 1 << 30));
  c.capacity = capacity;
  MPDQN_ASSIGN_OR_RETURN(c.reward_scale, r.Double("reward_scale", 1.0, 1e-9, 1e9));
  MPDQN_ASSIGN_OR_RETURN(c.truncation_as_terminal, r.Bool("compat_truncation_as_terminal", false));
  MPDQN_ASSIGN_OR_RETURN(c.store_all_nonterminal, r.Bool("compat_store_all_nonterminal", false));
  MPDQN_ASSIGN_OR_RETURN(c.first_return_zero, r.Bool("compat_first_return_zero", false));
  c.gamma = agent.gamma;
  c.observation_size = static_cast<int32_t>(agent.networks.state_size);
  c.parameter_size = static_cast<int32_t>(agent.networks.param_size());
  c.num_actions = static_cast<int32_t>(agent.networks.num_actions());
  c.score_size = nets::IsPdqnFamily(agent.networks.algorithm)
                     ? 0
                     : static_cast<int32_t>(agent.networks.num_actions());
  MPDQN_RETURN_IF_ERROR(c.Validate());
  return c;
}

}  // namespace mpdqn::learner
