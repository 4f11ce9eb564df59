// FlatParameters: a module's trainable parameters re-homed into one contiguous buffer (each
// parameter becomes a view of it) with a matching contiguous gradient buffer, so optimiser
// steps, gradient zeroing and clipping, and soft target updates are a few whole-buffer ops
// instead of a few ops per tensor (LibTorch's per-op overhead dominates at the paper's sizes).
// Frozen (requires_grad = false) parameters get a flat buffer of their own (no gradient).
//
// FlatAdam is torch 1.13's single-tensor Adam (β1, β2, ε; bias-corrected; no weight decay)
// evaluated on the flat buffers with the same expression order.
#pragma once

#include <torch/nn/module.h>
#include <torch/serialize/archive.h>

#include <vector>

namespace mpdqn::nets {

class FlatParameters {
 public:
  FlatParameters() = default;
  // Moves `module`'s trainable parameters into a new flat buffer (values preserved). Call
  // again after anything replaces the parameters' storage (e.g. Module::load).
  void Bind(torch::nn::Module& module);

  torch::Tensor& data() { return data_; }
  torch::Tensor& grad() { return grad_; }
  const std::vector<torch::Tensor>& trainable() const { return trainable_; }
  const std::vector<torch::Tensor>& frozen() const { return frozen_; }

  torch::Tensor& frozen_data() { return frozen_data_; }  // empty when there are none

  void ZeroGrad() { grad_.zero_(); }
  // Global 2-norm clipping as torch.nn.utils.clip_grad_norm_: gradients scaled by
  // min(1, max_norm / (norm + 1e-6)); the norm is taken over the flat buffer in one pass
  // (float rounding differs from the per-tensor norms by ~1 ulp). Returns the norm.
  double ClipGradNorm(double max_norm);

 private:
  static torch::Tensor Flatten(std::vector<torch::Tensor>& params);

  torch::Tensor data_, grad_, frozen_data_;
  std::vector<torch::Tensor> trainable_, frozen_;
};

// θ' ← τ·θ + (1 − τ)·θ' on every parameter (frozen included), flat where possible.
void SoftUpdate(FlatParameters& target, FlatParameters& source, double tau);

class FlatAdam {
 public:
  struct Options {
    double lr = 1e-3, beta1 = 0.9, beta2 = 0.999, eps = 1e-8;
  };
  FlatAdam() = default;
  FlatAdam(FlatParameters* params, Options options);
  void Step();
  int64_t steps() const { return step_; }
  void Save(torch::serialize::OutputArchive& archive) const;
  void Load(torch::serialize::InputArchive& archive);

 private:
  FlatParameters* params_ = nullptr;
  Options options_;
  torch::Tensor m_, v_;
  int64_t step_ = 0;
};

}  // namespace mpdqn::nets
