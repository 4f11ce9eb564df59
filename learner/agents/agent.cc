#include "learner/agents/agent.h"

#include <torch/nn/utils/clip_grad.h>
#include <torch/serialize.h>

#include "absl/strings/str_cat.h"
#include "common/status.h"
#include "learner/agents/paddpg_agent.h"
#include "learner/agents/pdqn_agent.h"

namespace mpdqn::learner {

absl::StatusOr<ParamLossWeighting> ParseWeighting(const std::string& name) {
  if (name == "none") return ParamLossWeighting::kNone;
  if (name == "weighted") return ParamLossWeighting::kWeighted;
  if (name == "average") return ParamLossWeighting::kAverage;
  if (name == "random_weighted") return ParamLossWeighting::kRandomWeighted;
  return absl::InvalidArgumentError(absl::StrCat(
      "unknown parameter-loss weighting '", name, "' (none, weighted, average, random_weighted)"));
}

absl::Status AgentConfig::Validate() const {
  RETURN_IF_ERROR(networks.Validate());
  if (batch_size < 1) return absl::InvalidArgumentError("batch_size must be >= 1");
  if (!(gamma >= 0.0 && gamma <= 1.0)) return absl::InvalidArgumentError("gamma outside [0, 1]");
  if (!(beta >= 0.0 && beta <= 1.0)) return absl::InvalidArgumentError("beta outside [0, 1]");
  if (!(lr_q > 0.0 && lr_actor > 0.0)) {
    return absl::InvalidArgumentError("learning rates must be positive");
  }
  if (!(tau_q > 0.0 && tau_q <= 1.0 && tau_actor > 0.0 && tau_actor <= 1.0)) {
    return absl::InvalidArgumentError("soft-update rates tau must be in (0, 1]");
  }
  if (!(adam_beta1 >= 0.0 && adam_beta1 < 1.0 && adam_beta2 >= 0.0 && adam_beta2 < 1.0 &&
        adam_eps > 0.0)) {
    return absl::InvalidArgumentError("bad Adam betas / eps");
  }
  if (!nets::IsPdqnFamily(networks.algorithm) &&
      (weighting != ParamLossWeighting::kNone || indexed || zero_index_gradients)) {
    return absl::InvalidArgumentError(
        "weighting / indexed / zero_index_gradients are P-DQN-family options");
  }
  return absl::OkStatus();
}

Agent::Agent(const AgentConfig& config, torch::Device device, uint64_t seed)
    : config_(config), device_(device), rng_(seed) {
  MPDQN_CHECK_OK(config.Validate());
  online_ = nets::PolicyNetworks(config.networks);
  target_ = nets::PolicyNetworks(config.networks);
  online_->to(device_);
  target_->to(device_);
  SyncTargets();
  target_->eval();
}

void Agent::SyncTargets() { nets::HardUpdate(*target_, *online_); }

absl::Status Agent::Save(const std::string& path) {
  try {
    torch::serialize::OutputArchive archive;
    torch::serialize::OutputArchive online, target;
    online_->save(online);
    target_->save(target);
    archive.write("online", online);
    archive.write("target", target);
    auto opts = optimizers();
    for (size_t i = 0; i < opts.size(); ++i) {
      torch::serialize::OutputArchive o;
      opts[i]->save(o);
      archive.write(absl::StrCat("optimizer", i), o);
    }
    archive.write("updates", torch::tensor(updates_));
    archive.save_to(path);
  } catch (const c10::Error& e) {
    return absl::InternalError(absl::StrCat("saving agent to '", path, "': ", e.what_without_backtrace()));
  }
  return absl::OkStatus();
}

absl::Status Agent::Load(const std::string& path) {
  try {
    torch::serialize::InputArchive archive;
    archive.load_from(path, device_);
    torch::serialize::InputArchive online, target;
    archive.read("online", online);
    archive.read("target", target);
    online_->load(online);
    target_->load(target);
    auto opts = optimizers();
    for (size_t i = 0; i < opts.size(); ++i) {
      torch::serialize::InputArchive o;
      archive.read(absl::StrCat("optimizer", i), o);
      opts[i]->load(o);
    }
    torch::Tensor updates;
    archive.read("updates", updates);
    updates_ = updates.item<int64_t>();
  } catch (const c10::Error& e) {
    return absl::DataLossError(
        absl::StrCat("loading agent from '", path, "': ", e.what_without_backtrace()));
  }
  return absl::OkStatus();
}

std::unique_ptr<Agent> MakeAgent(const AgentConfig& config, torch::Device device, uint64_t seed) {
  if (nets::IsPdqnFamily(config.networks.algorithm)) {
    return std::make_unique<PdqnAgent>(config, device, seed);
  }
  return std::make_unique<PaddpgAgent>(config, device, seed);
}

torch::Tensor InvertGradients(const torch::Tensor& delta, const torch::Tensor& values,
                              const torch::Tensor& low, const torch::Tensor& high) {
  torch::NoGradGuard no_grad;
  const torch::Tensor range = high - low;
  const torch::Tensor up = (high - values) / range;
  const torch::Tensor down = (values - low) / range;
  return torch::where(delta > 0, delta * up, delta * down);
}

namespace agent_internal {

torch::optim::AdamOptions AdamFor(const AgentConfig& c, double lr) {
  return torch::optim::AdamOptions(lr).betas({c.adam_beta1, c.adam_beta2}).eps(c.adam_eps);
}

void Trace(UpdateTrace* trace, const std::string& key, const torch::Tensor& t) {
  if (trace) trace->values[key] = t.detach().to(torch::kCPU).clone();
}

double ClipAndTrace(const std::vector<torch::Tensor>& params, double max_norm, UpdateTrace* trace,
                    const std::string& prefix) {
  double norm = 0.0;
  if (max_norm > 0.0) {
    norm = torch::nn::utils::clip_grad_norm_(params, max_norm);
    if (trace) {
      trace->values[prefix + ".grad_norm"] = torch::tensor(static_cast<float>(norm));
      trace->values[prefix + ".clip_coef"] = torch::tensor(std::min(1.0, max_norm / (norm + 1e-6)));
    }
  }
  if (trace) {
    int i = 0;  // counts only parameters with a gradient (the frozen passthrough has none)
    for (const torch::Tensor& p : params) {
      if (p.grad().defined()) Trace(trace, absl::StrCat(prefix, ".grads.", i++), p.grad());
    }
  }
  return norm;
}

}  // namespace agent_internal

}  // namespace mpdqn::learner
