#include "learner/agents/pdqn_agent.h"

#include <torch/autograd.h>
#include <torch/nn/functional/loss.h>

#include <cmath>

#include "absl/strings/str_cat.h"

namespace mpdqn::learner {
namespace {
void Trace(UpdateTrace* trace, const std::string& key, const torch::Tensor& t) {
  TraceTensor(trace, key, t);
}
}  // namespace

PdqnAgent::PdqnAgent(const AgentConfig& config, torch::Device device, uint64_t seed)
    : Agent(config, device, seed) {
  const int64_t p = config.networks.param_size();
  param_low_ = torch::full({p}, -1.0f).to(device_);
  param_high_ = torch::full({p}, 1.0f).to(device_);
  std::vector<int64_t> owner;
  for (int64_t k = 0; k < config.networks.num_actions(); ++k) {
    for (int64_t j = 0; j < config.networks.param_sizes[k]; ++j) owner.push_back(k);
  }
  block_of_param_ = torch::tensor(owner, torch::kInt64).to(device_);
}

torch::Tensor PdqnAgent::LossWeights(const torch::Tensor& actions, UpdateTrace* trace) {
  const int64_t k = config_.networks.num_actions();
  std::vector<double> w(k, 0.0);
  switch (config_.weighting) {
    case ParamLossWeighting::kNone:
    case ParamLossWeighting::kAverage:
      return torch::Tensor();
    case ParamLossWeighting::kWeighted: {
      const torch::Tensor counts = torch::bincount(actions.to(torch::kCPU), {}, k);
      for (int64_t a = 0; a < k; ++a) {
        w[a] = static_cast<double>(counts[a].item<int64_t>()) / actions.size(0);
      }
      break;
    }
    case ParamLossWeighting::kRandomWeighted: {
      if (trace && !trace->random_weights.empty()) {
        w = trace->random_weights;
      } else {
        std::uniform_real_distribution<double> u(0.0, 1.0);
        for (double& x : w) x = u(rng_);
      }
      double norm = 0.0;
      for (double x : w) norm += x * x;
      norm = std::sqrt(norm);
      for (double& x : w) x /= norm;
      break;
    }
  }
  std::vector<float> wf(w.begin(), w.end());
  return torch::tensor(wf).to(device_);
}

UpdateStats PdqnAgent::Update(const Batch& cpu_batch, UpdateTrace* trace) {
  const Batch b = cpu_batch.To(device_);
  nets::QNetwork& q = online_->q();
  nets::ParamActor& actor = online_->param_actor();
  UpdateStats stats;

  // (a) Q-network step on the TD (or mixed n-step) target.
  torch::Tensor target;
  {
    torch::NoGradGuard no_grad;
    const torch::Tensor next_x = target_->param_actor()->forward(b.next_states);
    const torch::Tensor next_q = target_->q().forward(b.next_states, next_x);
    const torch::Tensor q_prime = std::get<0>(next_q.max(1));
    const torch::Tensor off_policy = b.rewards + (1 - b.terminals) * config_.gamma * q_prime;
    target = config_.beta > 0.0
                 ? config_.beta * b.returns + (1.0 - config_.beta) * off_policy
                 : off_policy;
    Trace(trace, "q_step.next_action_parameters", next_x);
    Trace(trace, "q_step.next_q", next_q);
    Trace(trace, "q_step.q_prime", q_prime);
    Trace(trace, "q_step.off_policy_target", off_policy);
    Trace(trace, "q_step.target", target);
    if (config_.beta > 0.0) Trace(trace, "q_step.n_step_returns", b.returns);
  }
  const torch::Tensor q_values = q.forward(b.states, b.params);
  const torch::Tensor q_taken = q_values.gather(1, b.actions.view({-1, 1})).squeeze(1);
  const torch::Tensor q_loss = torch::nn::functional::mse_loss(q_taken, target);
  q_net_.ZeroGrad();
  q_loss.backward();
  stats.q_grad_norm = q_net_.ClipAndStep(config_.clip_grad, trace, "q_step");
  stats.q_loss = q_loss.item<double>();
  Trace(trace, "q_step.q_values", q_values);
  Trace(trace, "q_step.q_taken", q_taken);
  Trace(trace, "q_step.loss", q_loss);

  // (b) Parameter-actor step: ascend J = mean over the batch of Σ_k (weighted) Q_k, through
  // the Q-network as it is after step (a), with inverted gradients. The reference runs the
  // actor twice (without, then with gradient); one forward gives the same values.
  const torch::Tensor x = actor->forward(b.states);
  const torch::Tensor x_hat = x.detach().requires_grad_(true);
  const torch::Tensor q_hat = q.forward(b.states, x_hat);
  torch::Tensor q_weighted = q_hat;
  const torch::Tensor weights = LossWeights(b.actions, trace);
  if (weights.defined()) {
    q_weighted = weights * q_hat;
    Trace(trace, "actor_step.loss_weights", weights);
  } else if (config_.weighting == ParamLossWeighting::kAverage) {
    q_weighted = q_hat / static_cast<double>(config_.networks.num_actions());
  }
  const torch::Tensor objective =
      config_.indexed ? torch::mean(q_weighted.gather(1, b.actions.view({-1, 1})))
                      : torch::mean(torch::sum(q_weighted, 1));
  torch::Tensor delta = torch::autograd::grad({objective}, {x_hat})[0];
  Trace(trace, "actor_step.action_parameters", x_hat);
  Trace(trace, "actor_step.q", q_hat);
  Trace(trace, "actor_step.J", objective);
  Trace(trace, "actor_step.delta_a", delta);

  if (config_.inverting_gradients) {
    delta = InvertGradients(delta, x.detach(), param_low_, param_high_);
  }
  Trace(trace, "actor_step.delta_a_inverted", delta);
  if (config_.zero_index_gradients) {
    const torch::Tensor in_block = block_of_param_.unsqueeze(0) == b.actions.unsqueeze(1);
    delta = torch::where(in_block, delta, torch::zeros_like(delta));
  }
  Trace(trace, "actor_step.delta_a_final", delta);
  const torch::Tensor out = -torch::mul(delta, x);
  actor_net_.ZeroGrad();
  out.backward(torch::ones_like(out));
  stats.actor_grad_norm = actor_net_.ClipAndStep(config_.clip_grad, trace, "actor_step");
  stats.actor_objective = objective.item<double>();
  Trace(trace, "actor_step.surrogate_loss", out.sum());

  // (c) Soft target updates.
  q_net_.SoftUpdate();
  actor_net_.SoftUpdate();
  ++updates_;
  return stats;
}

}  // namespace mpdqn::learner
