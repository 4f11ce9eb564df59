#include "common/nets/flat_parameters.h"

#include <cmath>

#include "common/status.h"

namespace mpdqn::nets {

torch::Tensor FlatParameters::Flatten(std::vector<torch::Tensor>& params) {
  int64_t total = 0;
  for (const torch::Tensor& p : params) total += p.numel();
  if (params.empty()) return torch::Tensor();
  torch::Tensor flat = torch::empty({total}, params.front().options());
  int64_t offset = 0;
  for (torch::Tensor& p : params) {
    torch::Tensor view = flat.narrow(0, offset, p.numel()).view(p.sizes());
    view.copy_(p);
    p.set_data(view);
    offset += p.numel();
  }
  return flat;
}

void FlatParameters::Bind(torch::nn::Module& module) {
  torch::NoGradGuard no_grad;
  trainable_.clear();
  frozen_.clear();
  for (torch::Tensor& p : module.parameters()) (p.requires_grad() ? trainable_ : frozen_).push_back(p);
  MPDQN_CHECK(!trainable_.empty());
  data_ = Flatten(trainable_);
  frozen_data_ = Flatten(frozen_);
  grad_ = torch::zeros_like(data_);
  int64_t offset = 0;
  for (torch::Tensor& p : trainable_) {
    // backward accumulates in place into these views of the flat gradient buffer
    p.mutable_grad() = grad_.narrow(0, offset, p.numel()).view(p.sizes());
    offset += p.numel();
  }
}

double FlatParameters::ClipGradNorm(double max_norm) {
  torch::NoGradGuard no_grad;
  const torch::Tensor total = grad_.norm(2);
  grad_.mul_(torch::clamp(max_norm / (total + 1e-6), c10::nullopt, 1.0));
  return total.item<double>();
}

void SoftUpdate(FlatParameters& target, FlatParameters& source, double tau) {
  torch::NoGradGuard no_grad;
  target.data().copy_(source.data().mul(tau).add_(target.data().mul(1.0 - tau)));
  if (target.frozen_data().defined()) {
    torch::Tensor& t = target.frozen_data();
    t.copy_(source.frozen_data().mul(tau).add_(t.mul(1.0 - tau)));
  }
}

FlatAdam::FlatAdam(FlatParameters* params, Options options)
    : params_(params), options_(options) {
  m_ = torch::zeros_like(params->data());
  v_ = torch::zeros_like(params->data());
}

void FlatAdam::Step() {
  torch::NoGradGuard no_grad;
  const torch::Tensor& g = params_->grad();
  ++step_;
  m_.mul_(options_.beta1).add_(g, 1.0 - options_.beta1);
  v_.mul_(options_.beta2).addcmul_(g, g, 1.0 - options_.beta2);
  const double bc1 = 1.0 - std::pow(options_.beta1, static_cast<double>(step_));
  const double bc2 = 1.0 - std::pow(options_.beta2, static_cast<double>(step_));
  const torch::Tensor denom = (v_.sqrt() / std::sqrt(bc2)).add_(options_.eps);
  params_->data().addcdiv_(m_, denom, -options_.lr / bc1);
}

void FlatAdam::Save(torch::serialize::OutputArchive& archive) const {
  archive.write("m", m_);
  archive.write("v", v_);
  archive.write("step", torch::tensor(step_));
}

void FlatAdam::Load(torch::serialize::InputArchive& archive) {
  torch::Tensor m, v, step;
  archive.read("m", m);
  archive.read("v", v);
  archive.read("step", step);
  MPDQN_CHECK(m.numel() == m_.numel() && v.numel() == v_.numel());
  torch::NoGradGuard no_grad;
  m_.copy_(m);
  v_.copy_(v);
  step_ = step.item<int64_t>();
}

}  // namespace mpdqn::nets
