#include "learner/agents/paddpg_agent.h"

#include <torch/autograd.h>
#include <torch/nn/functional/loss.h>

#include "absl/strings/str_cat.h"

namespace mpdqn::learner {
namespace {
void Trace(UpdateTrace* trace, const std::string& key, const torch::Tensor& t) {
  TraceTensor(trace, key, t);
}
}  // namespace

PaddpgAgent::PaddpgAgent(const AgentConfig& config, torch::Device device, uint64_t seed)
    : Agent(config, device, seed) {
  const int64_t n = config.networks.num_actions() + config.networks.param_size();
  low_ = torch::full({n}, -1.0f).to(device_);
  high_ = torch::full({n}, 1.0f).to(device_);
}

UpdateStats PaddpgAgent::Update(const Batch& cpu_batch, UpdateTrace* trace) {
  const Batch b = cpu_batch.To(device_);
  nets::DdpgActor& actor = online_->ddpg_actor();
  nets::DdpgCritic& critic = online_->critic();
  const int64_t k = config_.networks.num_actions();
  const torch::Tensor rewards = b.rewards.unsqueeze(1), terminals = b.terminals.unsqueeze(1);
  UpdateStats stats;

  // Critic step on r + (1 − d)γ Q'(s', μ'(s')) (the target actor's continuous α', x').
  torch::Tensor target;
  {
    torch::NoGradGuard no_grad;
    auto [next_alpha, next_x] = target_->ddpg_actor()->forward(b.next_states);
    const torch::Tensor next_q = target_->critic()->forward(b.next_states, next_alpha, next_x);
    const torch::Tensor off_policy = rewards + (1 - terminals) * config_.gamma * next_q;
    target = config_.beta > 0.0
                 ? config_.beta * b.returns.unsqueeze(1) + (1.0 - config_.beta) * off_policy
                 : off_policy;
    Trace(trace, "critic_step.next_actions", next_alpha);
    Trace(trace, "critic_step.next_action_parameters", next_x);
    Trace(trace, "critic_step.next_q", next_q);
    Trace(trace, "critic_step.off_policy_target", off_policy);
    Trace(trace, "critic_step.target", target);
    if (config_.beta > 0.0) Trace(trace, "critic_step.n_step_returns", b.returns.unsqueeze(1));
  }
  const torch::Tensor q_values = critic->forward(b.states, b.scores, b.params);
  const torch::Tensor loss = torch::nn::functional::mse_loss(q_values, target);
  q_net_.ZeroGrad();
  loss.backward();
  stats.q_grad_norm = q_net_.ClipAndStep(config_.clip_grad, trace, "critic_step");
  stats.q_loss = loss.item<double>();
  Trace(trace, "critic_step.q_values", q_values);
  Trace(trace, "critic_step.loss", loss);

  // Actor step: δ = ∂ mean(Q(s, α̂, x̂)) / ∂(α̂, x̂), inverted, applied through the actor (one
  // actor forward; the reference runs it twice for the same values).
  auto [alpha, x] = actor->forward(b.states);
  Trace(trace, "actor_step.actions", alpha);
  Trace(trace, "actor_step.action_parameters", x);
  const torch::Tensor ax = torch::cat({alpha, x}, 1);
  const torch::Tensor c = ax.detach().requires_grad_(true);
  const torch::Tensor q_hat =
      critic->forward(b.states, c.slice(1, 0, k), c.slice(1, k, c.size(1)));
  const torch::Tensor objective = torch::mean(q_hat);
  torch::Tensor delta = torch::autograd::grad({objective}, {c})[0];
  Trace(trace, "actor_step.q", q_hat);
  Trace(trace, "actor_step.J", objective);
  Trace(trace, "actor_step.delta_a", delta);
  if (config_.inverting_gradients) delta = InvertGradients(delta, ax.detach(), low_, high_);
  Trace(trace, "actor_step.delta_a_inverted", delta);
  const torch::Tensor out = -torch::mul(delta, ax);
  actor_net_.ZeroGrad();
  out.backward(torch::ones_like(out));
  stats.actor_grad_norm = actor_net_.ClipAndStep(config_.clip_grad, trace, "actor_step");
  stats.actor_objective = objective.item<double>();
  Trace(trace, "actor_step.surrogate_loss", out.sum());

  actor_net_.SoftUpdate();
  q_net_.SoftUpdate();
  ++updates_;
  return stats;
}

}  // namespace mpdqn::learner
