// J[i, k, j] = ∂Q(s_i, x_i)_k / ∂x_ij by autograd, for the Q-network tests.
#pragma once

#include <torch/autograd.h>

#include <vector>

#include "common/nets/q_network.h"

namespace mpdqn::testing {

inline torch::Tensor Jacobian(nets::QNetwork& q, const torch::Tensor& s, const torch::Tensor& x0) {
  torch::Tensor x = x0.clone().set_requires_grad(true);
  const torch::Tensor values = q.forward(s, x);
  std::vector<torch::Tensor> rows;
  for (int64_t k = 0; k < values.size(1); ++k) {
    rows.push_back(torch::autograd::grad({values.select(1, k).sum()}, {x}, {}, true)[0]);
  }
  return torch::stack(rows, 1);
}

}  // namespace mpdqn::testing
