#include "common/nets/policy.h"

#include <algorithm>
#include <numeric>

#include "absl/strings/str_cat.h"
#include "common/status.h"

namespace mpdqn::nets {

PolicyNetworksImpl::PolicyNetworksImpl(const NetworkConfig& c) : config_(c) {
  MPDQN_CHECK_OK(c.Validate());
  const int64_t p = c.param_size(), k = c.num_actions();
  torch::Tensor pt_w = torch::zeros({p, c.state_size});
  torch::Tensor pt_b = torch::zeros({p});
  if (!c.passthrough_weight.empty()) {
    pt_w = torch::tensor(c.passthrough_weight).reshape({p, c.state_size});
  }
  if (!c.passthrough_bias.empty()) pt_b = torch::tensor(c.passthrough_bias);
  if (IsPdqnFamily(c.algorithm)) {
    q_ = MakeQNetwork(QNetworkConfig{HeadOf(c.algorithm), c.state_size, c.param_sizes, c.q_hidden,
                                     c.q_activation, c.q_output_std});
    register_module("q", q_);
    param_actor_ = register_module(
        "param_actor",
        ParamActor(ParamActorConfig{c.state_size, p, c.actor_hidden, c.actor_activation,
                                    c.actor_output_std}));
    param_actor_->SetPassthrough(pt_w, pt_b);
  } else {
    ddpg_actor_ = register_module(
        "actor", DdpgActor(DdpgActorConfig{c.state_size, k, p, c.actor_hidden, c.actor_activation,
                                           c.actor_output_std}));
    ddpg_actor_->SetPassthrough(pt_w, pt_b);
    critic_ = register_module(
        "critic", DdpgCritic(DdpgCriticConfig{c.state_size, k, p, c.q_hidden, c.q_activation,
                                              c.q_output_std}));
  }
}

GreedyActions PolicyNetworksImpl::Act(const torch::Tensor& states) {
  torch::NoGradGuard no_grad;
  GreedyActions out;
  if (IsPdqnFamily(config_.algorithm) && states.device().is_cpu() &&
      states.scalar_type() == torch::kFloat32 && param_actor_->parameters()[0].device().is_cpu()) {
    // The dense kernels: one pass of plain matrix products, no per-op dispatch.
    const torch::Tensor s = states.contiguous();
    const int64_t n = s.size(0), k_count = config_.num_actions();
    out.params = torch::empty({n, config_.param_size()});
    out.values = torch::empty({n, k_count});
    dense::MlpTape actor_tape;
    dense::QTape q_tape;
    dense::ActorForward(param_actor_->Dense(), s.data_ptr<float>(), n, &actor_tape,
                        out.params.data_ptr<float>());
    dense::QForward(q_->Dense(), s.data_ptr<float>(), out.params.data_ptr<float>(), n, &q_tape,
                    out.values.data_ptr<float>());
    out.actions = torch::empty({n}, torch::kInt64);
    const float* v = out.values.data_ptr<float>();
    int64_t* a = out.actions.data_ptr<int64_t>();
    for (int64_t i = 0; i < n; ++i) {
      a[i] = std::max_element(v + i * k_count, v + (i + 1) * k_count) - (v + i * k_count);
    }
    return out;
  }
  if (IsPdqnFamily(config_.algorithm)) {
    out.params = param_actor_->forward(states);
    out.values = q_->forward(states, out.params);
  } else {
    auto [alpha, x] = ddpg_actor_->forward(states);
    out.params = x;
    out.values = alpha;
  }
  out.actions = out.values.argmax(1);
  return out;
}

std::vector<torch::nn::Module*> PolicyNetworksImpl::ActingModules() {
  if (IsPdqnFamily(config_.algorithm)) return {param_actor_.get(), q_.get()};
  return {ddpg_actor_.get()};
}

std::vector<NamedTensor> ExportParameters(const std::vector<torch::nn::Module*>& modules) {
  std::vector<NamedTensor> out;
  for (size_t m = 0; m < modules.size(); ++m) {
    for (const auto& item : modules[m]->named_parameters()) {
      torch::Tensor t = item.value().detach().to(torch::kCPU).contiguous();
      NamedTensor nt;
      nt.name = absl::StrCat(m, ".", item.key());
      nt.shape = t.sizes().vec();
      nt.data.assign(t.data_ptr<float>(), t.data_ptr<float>() + t.numel());
      out.push_back(std::move(nt));
    }
  }
  return out;
}

absl::Status ImportParameters(const std::vector<NamedTensor>& tensors,
                              const std::vector<torch::nn::Module*>& modules) {
  std::vector<torch::Tensor> targets;
  std::vector<std::string> names;
  for (size_t m = 0; m < modules.size(); ++m) {
    for (const auto& item : modules[m]->named_parameters()) {
      targets.push_back(item.value());
      names.push_back(absl::StrCat(m, ".", item.key()));
    }
  }
  if (targets.size() != tensors.size()) {
    return absl::InvalidArgumentError(absl::StrCat("expected ", targets.size(), " tensors, got ",
                                                   tensors.size()));
  }
  for (size_t i = 0; i < targets.size(); ++i) {
    const NamedTensor& t = tensors[i];
    if (t.name != names[i]) {
      return absl::InvalidArgumentError(
          absl::StrCat("tensor ", i, " is '", t.name, "', expected '", names[i], "'"));
    }
    if (t.shape != targets[i].sizes().vec() ||
        static_cast<int64_t>(t.data.size()) != targets[i].numel()) {
      return absl::InvalidArgumentError(absl::StrCat("tensor '", t.name, "' has the wrong shape"));
    }
  }
  torch::NoGradGuard no_grad;
  for (size_t i = 0; i < targets.size(); ++i) {
    torch::Tensor src = torch::from_blob(const_cast<float*>(tensors[i].data.data()),
                                         targets[i].sizes(), torch::kFloat32);
    targets[i].copy_(src);
  }
  return absl::OkStatus();
}

}  // namespace mpdqn::nets
