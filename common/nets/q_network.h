// Q-networks of the P-DQN family behind one interface, Q(s, x) → [B, K], with three heads:
//
//   single-pass (P-DQN):  Mlp([s, x]) → K                      (every Q_k sees all of x)
//   multi-pass  (MP-DQN): rows kB..kB+B−1 = [s, x ⊙ m_k] for k < K, one Mlp pass over K·B
//                         rows, Q[:, k] = out[kB..kB+B−1, k]  (Q_k sees x_k only)
//   split       (SP-DQN): Q[:, k] = Mlp_k([s, x_k]) → 1       (K separate networks)
//
// The head is chosen once by MakeQNetwork; agents and policies only see QNetwork.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "common/nets/mlp.h"

namespace mpdqn::nets {

const char* QHeadName(QHead head);

struct QNetworkConfig {
  QHead head = QHead::kMultiPass;
  int64_t state_size = 0;
  std::vector<int64_t> param_sizes;  // P_k per action; K = param_sizes.size()
  std::vector<int64_t> hidden;
  Activation activation = Activation::kReLU;
  double output_init_std = -1.0;  // see MlpConfig

  int64_t num_actions() const { return static_cast<int64_t>(param_sizes.size()); }
  int64_t param_size() const;
  std::vector<int64_t> offsets() const;  // o_0 .. o_K
};

class QNetwork : public torch::nn::Module {
 public:
  // state [B, S], params [B, P] → Q [B, K].
  virtual torch::Tensor forward(const torch::Tensor& state, const torch::Tensor& params) = 0;
  const QNetworkConfig& config() const { return config_; }
  // A view of the weights (and gradients) for the dense kernels; the same head.
  virtual dense::QNet Dense() = 0;

 protected:
  explicit QNetwork(QNetworkConfig config) : config_(std::move(config)) {}
  QNetworkConfig config_;
};

std::shared_ptr<QNetwork> MakeQNetwork(const QNetworkConfig& config);

}  // namespace mpdqn::nets
